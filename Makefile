# The whole set-up on a fresh machine is `make demo` and `make test`.
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
WARM   := $(VENV)/.warm
TOOLS  := $(VENV)/.tools
OUT    ?= demo-out

.PHONY: setup demo test bench fuzz herd flock models motion clean

setup: $(STAMP) $(WARM)

$(STAMP): pyproject.toml
	@command -v $(PYTHON) >/dev/null || { \
	  echo "make setup: $(PYTHON) not found; installing it with apt-get"; \
	  apt-get update && apt-get install -y python3.11 python3.11-venv; }
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,dask]'
	@touch $(STAMP)

# numba's cache of every kernel (and pymatting's), so that no command compiles on first use
# (python -m zoopraxis.warm; again when a kernel's source changes: numba keys its cache on it).
$(WARM): $(STAMP) src/zoopraxis/warm.py src/zoopraxis/cycle/_kernels.py src/zoopraxis/viz/_raster.py src/zoopraxis/render/_composite.py src/zoopraxis/render/_inpaint_kernels.py src/zoopraxis/warp/_box_kernels.py
	$(BIN)/python -m zoopraxis.warm
	@touch $(WARM)

demo: setup
	$(BIN)/zoopraxis demo --out $(OUT)

# The validators the export tests run (issue 6): Khronos' glTF validator (npm, pinned),
# tovrmlx3d from Debian's view3dscene, and Blender (Debian's, with the numpy of its Python)
# whose glTF importer opens the models, and Debian's chromium for the studio's browser tests.
# Installed where missing (checked again when this Makefile changes); a failed install is said
# loudly and those tests skip with the reason, except in CI (CI=true), where they fail.
$(TOOLS): Makefile
	@command -v tovrmlx3d >/dev/null || { apt-get update -qq && apt-get install -y -qq --no-install-recommends view3dscene; } \
	  || echo "make: WARNING: could not install view3dscene (tovrmlx3d); the VRML validation tests will skip (fail with CI=true)"
	@command -v npm >/dev/null || { apt-get update -qq && apt-get install -y -qq --no-install-recommends nodejs npm; } \
	  || echo "make: WARNING: could not install nodejs and npm"
	@test -d tests/export/node_modules/gltf-validator || npm ls -g gltf-validator >/dev/null 2>&1 \
	  || (cd tests/export && npm install --no-save --no-audit --no-fund --silent gltf-validator@2.0.0-dev.3.10) \
	  || echo "make: WARNING: could not install gltf-validator (npm); the glTF validation tests will skip (fail with CI=true)"
	@command -v blender >/dev/null && /usr/bin/python3 -c "import numpy" 2>/dev/null \
	  || { apt-get update -qq && apt-get install -y -qq --no-install-recommends blender python3-numpy; } \
	  || echo "make: WARNING: could not install blender; the Blender import tests will skip (fail with CI=true)"
	@test -x /usr/bin/chromium || { apt-get update -qq && apt-get install -y -qq --no-install-recommends chromium; } \
	  || echo "make: WARNING: could not install chromium; the studio's browser tests will skip (fail with CI=true)"
	@# the stamp only when all are there, so a failed install is tried again next time
	@command -v tovrmlx3d >/dev/null && command -v blender >/dev/null && test -x /usr/bin/chromium && { test -d tests/export/node_modules/gltf-validator \
	  || npm ls -g gltf-validator >/dev/null 2>&1; } && touch $(TOOLS) || true

test: setup $(TOOLS)
	$(BIN)/python -m pytest -q

bench: setup
	$(BIN)/python benchmarks/run.py

# Coverage-guided fuzzing (atheris, libFuzzer) of the command line and the picture readers,
# FUZZ_SECONDS each, run once outside the suite (tests/fuzz/fuzz_atheris.py); the suite's
# hypothesis tests cover the same ground in a fixed budget. atheris is no dependency.
FUZZ_SECONDS ?= 120
fuzz: setup
	$(BIN)/python -m pip install --quiet atheris==3.0.0
	$(BIN)/python tests/fuzz/fuzz_atheris.py cli $(FUZZ_SECONDS)
	$(BIN)/python tests/fuzz/fuzz_atheris.py readers $(FUZZ_SECONDS)

# The example project of a herd photograph (examples/herd/README.md); needs ../shared.
herd: setup
	mkdir -p examples/herd/images
	cp ../shared/data/groups/darknet_horses.jpg examples/herd/images/
	$(BIN)/zoopraxis extract examples/herd --sheet examples/herd/out/sheet.png
	$(BIN)/zoopraxis animate examples/herd --format gif,mp4

# The example project of a flock illustration (examples/flock/README.md); needs ../shared.
flock: setup
	mkdir -p examples/flock/images
	cp ../shared/data/groups/flock_of_birds_illustration.jpg examples/flock/images/
	$(BIN)/zoopraxis extract examples/flock --sheet examples/flock/out/sheet.png
	$(BIN)/zoopraxis order examples/flock --plot examples/flock/out/graph.png
	$(BIN)/zoopraxis animate examples/flock --format gif,mp4

# The example 3D models (examples/models/README.md); needs ../shared.
MODELS := examples/models/out
ZEBRAFISH := ../shared/data/undulation/stytra_zebrafish/freeswim
CAMEL := ../shared/data/davis/camel
models: setup
	mkdir -p $(MODELS)
	for s in glb gltf wrl obj; do \
	  $(BIN)/zoopraxis model3d $(ZEBRAFISH)/frames/00100.png --background $(ZEBRAFISH)/background.png \
	    --no-parts --head right --out $(MODELS)/zebrafish.$$s --preview $(MODELS)/zebrafish.png || exit 1; \
	  $(BIN)/zoopraxis model3d $(CAMEL)/frames/00020.jpg --mask $(CAMEL)/masks/00020.png \
	    --head right --out $(MODELS)/camel.$$s --preview $(MODELS)/camel.png || exit 1; \
	done

# Synthesised motion of every kind (examples/motion/README.md; needs ../shared): animated GLB
# and VRML, the states as JSON, a preview clip and the README's strip of it.
MOTION := examples/motion/out
UNDULATION := ../shared/data/undulation
motion: setup
	mkdir -p $(MOTION)
	$(BIN)/zoopraxis synth snake --from $(UNDULATION)/wormtracer_celegans --seconds 10 \
	  --out $(MOTION)/snake.glb --out $(MOTION)/snake.wrl --json $(MOTION)/snake.json --preview $(MOTION)/snake.gif
	$(BIN)/zoopraxis synth water-snake --from $(UNDULATION)/fishmechr/lamprey_midline_50fps.csv --seconds 10 \
	  --out $(MOTION)/water-snake.glb --out $(MOTION)/water-snake.wrl --json $(MOTION)/water-snake.json \
	  --preview $(MOTION)/water-snake.gif
	$(BIN)/zoopraxis synth lizard --from $(UNDULATION)/wormtracer_celegans --seconds 10 \
	  --out $(MOTION)/lizard.glb --out $(MOTION)/lizard.wrl --json $(MOTION)/lizard.json --preview $(MOTION)/lizard.gif
	$(BIN)/zoopraxis synth quadruped --from ../shared/data/silhouettes/skimage_horse.png --gait ../shared/data/davis/camel \
	  --head right --seconds 10 --out $(MOTION)/quadruped.glb --out $(MOTION)/quadruped.wrl \
	  --json $(MOTION)/quadruped.json --preview $(MOTION)/quadruped.gif
	for k in snake water-snake lizard quadruped; do \
	  $(BIN)/python examples/motion/strip.py $(MOTION)/$$k.gif examples/motion/$$k.png || exit 1; done

clean:
	rm -rf $(VENV) $(OUT) build dist src/*.egg-info
