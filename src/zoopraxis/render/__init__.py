"""Rendering the animation (Xu et al. 2008, section 5, "Rendering"): trajectories drawn by
the user, foot anchoring for walkers (Fig. 7b), morphing and compositing of the individuals
with motion blur (Brostow and Essa 2001), and the background under the animals inpainted.

Conventions: pictures RGBA ``uint8`` indexed ``[row, col]``, backgrounds RGB float32 in
[0, 1]; points ``(x, y)`` float64 pixels; times in seconds.
"""

from zoopraxis.render._anchor import AnchorTrack
from zoopraxis.render._animate import Backdrop, Individual, PoseLibrary, feet_y, render_frame
from zoopraxis.render._feet import Feet, find_feet
from zoopraxis.render._inpaint import exemplar_offsets, inpaint
from zoopraxis.render._trajectory import Trajectory

__all__ = ["AnchorTrack", "Backdrop", "Feet", "Individual", "PoseLibrary", "Trajectory", "exemplar_offsets", "feet_y",
           "find_feet", "inpaint", "render_frame"]
