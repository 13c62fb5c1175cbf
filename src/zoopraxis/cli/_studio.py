"""The studio command: a local web editor over a project folder."""

from __future__ import annotations

from pathlib import Path

import typer

from zoopraxis.cli._app import _about, app


@app.command()
def studio(
    project: Path = typer.Argument(..., help="The project folder to open (or, with --create, to make)."),
    port: int = typer.Option(8765, help="The port (0: a free one)."),
    host: str = typer.Option("127.0.0.1", help="The address to bind; the default serves this machine only."),
    browser: bool = typer.Option(True, "--browser/--no-browser", help="Open the page in the browser."),
    create: bool = typer.Option(False, "--create", help="Make the project folder first from the --picture files."),
    picture: list[Path] = typer.Option([], help="A picture of the new project (with --create); repeat for several."),
) -> None:
    """Edit a project in the browser: boxes and strokes, ordering, trajectories, preview, export.

    Every change is saved to PROJECT at once; undo and redo keep a history in
    PROJECT/out/studio/history/. Requests from other sites (a foreign Host or Origin) are refused.

    Example: zoopraxis studio myherd --create --picture herd.jpg
    """
    _about(project)
    if not 0 <= port <= 65535:
        raise typer.BadParameter(f"--port: expected 0..65535, got {port}")
    from zoopraxis.project.folder import ProjectFolder
    from zoopraxis.studio import serve
    from zoopraxis.studio.server import check_address

    if create and not picture:
        raise typer.BadParameter(f"{project}: --create needs at least one --picture")
    if picture and not create:
        raise typer.BadParameter(f"{project}: --picture is for a new project (with --create)")
    if not create:
        ProjectFolder(project)  # a missing or broken project: one line, exit 2 (and no warning before it)
    check_address(host, port)  # before a project is made
    if create:
        from zoopraxis.io import create_project

        created = create_project(project, picture)
        typer.echo(f"created {created.root} with {len(created.images)} picture(s): {', '.join(created.images)}")
    if host not in ("127.0.0.1", "localhost", "::1"):
        typer.echo(f"zoopraxis: warning: serving on {host}, which other machines may reach", err=True)

    serve(project, host=host, port=port, browser=browser, say=typer.echo)
