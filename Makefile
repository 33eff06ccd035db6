# cablebot: `make run` serves the simulated robot on port 8080; `make test` runs every check.
# Both install what is missing first (and only what is missing, at the pinned versions).

SHELL := bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help

ROOT := $(CURDIR)
TOOLS := $(ROOT)/tools
export CARGO_TARGET_DIR ?= $(ROOT)/target
# npm's binaryen last: a native wasm-opt (Debian's binaryen) wins where there is one.
export PATH := $(HOME)/.cargo/bin:$(PATH):$(TOOLS)/node_modules/.bin

CARGO_LEPTOS_VERSION := 0.3.5
CARGO_DEB_VERSION := 3.8.0
# npm's binaryen, where no native wasm-opt can be installed (.wasm-opt below).
BINARYEN_VERSION := 132
# The wasm-bindgen CLI must be exactly the version of the crate in Cargo.lock.
WASM_BINDGEN_VERSION := $(shell awk '/^name = "wasm-bindgen"$$/ { getline; gsub(/version = |"/, ""); print }' Cargo.lock)
CHROMIUM ?= /usr/bin/chromium
# cargo-leptos always writes the site under the workspace, whatever CARGO_TARGET_DIR says.
SITE_ROOT := $(ROOT)/target/site
# The one release build of the server: the Phidget backend built in (`--backend sim`, the default, for `make run`
# and the tests), the binary the Debian package ships; libphidget22 beside it, where its RUNPATH looks
# (server/build.rs).
SERVER := $(CARGO_TARGET_DIR)/release/cablebot
# Phidgets' own libphidget22 (from their PyPI wheel; Debian has none), for the tests and the package.
LIBPHIDGET22 := $(TOOLS)/libphidget22
# The Raspberry Pi's (64-bit Raspberry Pi OS) target, for `make dist-arm64`; everything its build and test make (a
# Debian sid root with the compiler, bookworm's arm64 C library, a bookworm arm64 root for the test, the cross
# target directory) lives in this folder, made once and reused (scripts/arm64-toolchain.sh).
ARM64 := aarch64-unknown-linux-gnu
ARM64_BUILD := $(CARGO_TARGET_DIR)/arm64

.PHONY: help tools tools-background test-tools libphidget22 run build dist dist-arm64 test fmt-check clippy unit wasm-test \
        api-release install-test install-test-arm64 test-slow e2e python-test python-wheel bench bench-geometry bench-reactive bench-fk bench-load bench-programs bench-platform bench-web clean

help:
	@echo "make run    install what is missing, build, serve the simulated robot on http://localhost:8080"
	@echo "make test   install what is missing, then format, lint, unit, wasm, build and browser tests"
	@echo "make bench  benchmarks (figures go to docs/PERFORMANCE.md): geometry, FK side by side, load"
	@echo "make test-slow  the Raspberry Pi package built and installed in a bookworm arm64 root under qemu (the first time 1–2 h)"
	@echo "make dist   the Debian package (amd64) in target/debian/; make dist-arm64 for a Raspberry Pi"

# ---- tools: each step checks first and does nothing when the right version is there ----

# The tools compiled from crates.io are built without their own release profiles' fat LTO and single codegen unit
# (cargo-leptos's): on a 2-core machine that last step ran alone on one core for minutes. They are built at
# opt-level 0, which compiles fastest; what they do per build takes seconds, but for the few crates whose speed
# shows, optimised: brotli and gzip (cargo-leptos's --precompress of ~430 files), the WASM reader and writer and the
# splitter and bindgen passes over the 2 MB module (docs/PERFORMANCE.md, "make test on a fresh machine").
TOOL_BUILD := CARGO_PROFILE_RELEASE_LTO=false CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 CARGO_PROFILE_RELEASE_OPT_LEVEL=0 \
              CARGO_PROFILE_RELEASE_DEBUG=false
HOT_CRATES := brotli brotli-decompressor miniz_oxide walrus wasmparser wasm-encoder wasm_split_cli_support \
              wasm-bindgen-cli-support md-5
TOOL_CONFIG := $(foreach crate,$(HOT_CRATES),--config 'profile.release.package.$(crate).opt-level=3')

# The three compiled tools (about 20 min on a fresh 2-core machine, cargo-leptos most of it). `make test` compiles
# them in the background while formatting, lints and the Rust tests run (tools-background); a step that needs one
# waits for that compile first (WAIT_FOR_TOOLS), then checks, and makes it itself if the background failed.
COMPILED_TOOLS := $(TOOLS)/.wasm-bindgen-$(WASM_BINDGEN_VERSION) $(TOOLS)/.cargo-leptos-$(CARGO_LEPTOS_VERSION) \
                  $(TOOLS)/.cargo-deb-$(CARGO_DEB_VERSION)
TOOLS_LOCK := $(TOOLS)/.compiling.lock
TOOLS_LOG := $(TOOLS)/compiling.log
WAIT_FOR_TOOLS := [ -n "$${CABLEBOT_COMPILING_TOOLS:-}" ] || [ ! -e $(TOOLS_LOCK) ] || \
                  flock -n $(TOOLS_LOCK) true || { echo "waiting for the tools compiling in the background ($(TOOLS_LOG))"; \
                  flock $(TOOLS_LOCK) true; tail -n 1 $(TOOLS_LOG); }

tools: $(TOOLS)/.wasm32 $(TOOLS)/.cargo-leptos-$(CARGO_LEPTOS_VERSION) \
       $(TOOLS)/.wasm-bindgen-$(WASM_BINDGEN_VERSION) $(TOOLS)/.wasm-opt

# Starts the compile of the missing compiled tools and returns. The lock is taken here and handed to the background
# job, so a step that waits can never run before it has started; the job runs at a lower priority than the phases
# beside it, whose times stay comparable, and uses the processor they leave idle (tests running, linking).
tools-background:
	@mkdir -p $(TOOLS)
	@if $(MAKE) --no-print-directory -q $(COMPILED_TOOLS); then exit 0; fi; \
	 echo "checking and compiling the tools in the background (log: $(TOOLS_LOG)); the steps that need them wait"; \
	 { flock 9; ( start=$$(date +%s); \
	   if CABLEBOT_COMPILING_TOOLS=1 nice -n 10 $(MAKE) --no-print-directory $(COMPILED_TOOLS); \
	   then echo "the tools compiled in the background in $$(( $$(date +%s) - start )) s"; \
	   else echo "the background compile of the tools failed: the step that needs them makes them again"; fi \
	 ) </dev/null >$(TOOLS_LOG) 2>&1 & } 9>$(TOOLS_LOCK)

$(TOOLS)/.wasm32:
	@mkdir -p $(TOOLS)
	rustup target list --installed | grep -qx wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown
	@touch $@

$(TOOLS)/.cargo-leptos-$(CARGO_LEPTOS_VERSION):
	@mkdir -p $(TOOLS)
	@$(WAIT_FOR_TOOLS)
	cargo leptos --version 2>/dev/null | grep -qw $(CARGO_LEPTOS_VERSION) \
	  || $(TOOL_BUILD) cargo install $(TOOL_CONFIG) --locked cargo-leptos@$(CARGO_LEPTOS_VERSION) --features no_downloads
	@touch $@

$(TOOLS)/.wasm-bindgen-$(WASM_BINDGEN_VERSION):
	@mkdir -p $(TOOLS)
	@$(WAIT_FOR_TOOLS)
	wasm-bindgen --version 2>/dev/null | grep -qw $(WASM_BINDGEN_VERSION) \
	  || $(TOOL_BUILD) cargo install $(TOOL_CONFIG) wasm-bindgen-cli --version $(WASM_BINDGEN_VERSION)
	@touch $@

# wasm-opt (cargo-leptos runs it on the main module and each of its ~140 chunks): Debian's binaryen, native, where
# apt-get can install it; otherwise npm's, binaryen compiled to WASM, which took about 3.5 min of every release
# build against seconds (docs/PERFORMANCE.md).
$(TOOLS)/.wasm-opt:
	@mkdir -p $(TOOLS)
	command -v wasm-opt >/dev/null \
	  || ( command -v apt-get >/dev/null && apt-get update && apt-get install -y --no-install-recommends binaryen ) \
	  || npm install --prefix $(TOOLS) --no-save --no-audit --no-fund binaryen@$(BINARYEN_VERSION)
	wasm-opt --version
	@touch $@

# Always run: the script does nothing when the pinned version is there.
libphidget22:
	phidget-double/install-real-libphidget22.sh $(LIBPHIDGET22)

$(TOOLS)/.cargo-deb-$(CARGO_DEB_VERSION):
	@mkdir -p $(TOOLS)
	@$(WAIT_FOR_TOOLS)
	cargo deb --version 2>/dev/null | grep -qw $(CARGO_DEB_VERSION) \
	  || $(TOOL_BUILD) cargo install $(TOOL_CONFIG) --locked cargo-deb@$(CARGO_DEB_VERSION)
	@touch $@

end2end/node_modules/.installed: end2end/package.json end2end/package-lock.json
	cd end2end && npm ci --no-audit --no-fund
	@touch $@

$(CHROMIUM):
	(apt-get update && apt-get install -y --no-install-recommends chromium) || \
	  (echo "cannot install Debian's chromium: install it by hand (apt-get install chromium)" >&2; exit 1)

# ---- build and run ----

# The release site and server; then the WASM chunks' loader and the main script named after their content, which
# cargo-leptos does not do for the loader (bundle-names/), so that a browser keeps every bundle file. The server
# links Phidgets' libphidget22 (found by the linker's LIBRARY_PATH), copied beside the binary, where the binary's
# RUNPATH finds it after /usr/lib/cablebot (server/build.rs).
build: tools libphidget22
	LIBRARY_PATH=$(LIBPHIDGET22) cargo leptos build --release --precompress --split --bin-features phidget
	cargo run --release --quiet -p cablebot-bundle-names -- $(SITE_ROOT)/pkg $(CARGO_TARGET_DIR)/release/hash.txt
	cp -L $(LIBPHIDGET22)/libphidget22.so.0 $(CARGO_TARGET_DIR)/release/libphidget22.so.0

run: build
	$(SERVER) --addr 0.0.0.0:8080 --site-root $(SITE_ROOT)

# The Debian package: target/debian/cablebot_<version>_amd64.deb, the packaged server, the site and the
# configuration (packaging/, server/Cargo.toml's [package.metadata.deb]). Install it with
# `sudo apt install ./target/debian/cablebot_*.deb`. Beside it, the Python package's wheel (python-wheel).
dist: build $(TOOLS)/.cargo-deb-$(CARGO_DEB_VERSION) python-wheel
	cargo deb -p cablebot --no-build

# The `cablebot` Python package as a wheel, for the school's machines: `pip install cablebot-*.whl`. pip fetches
# the build backend (setuptools) from PyPI.
python-wheel:
	rm -rf clients/python/build  # setuptools would put a deleted module's stale copy in the wheel
	python3 -m pip wheel --quiet --disable-pip-version-check --no-deps --wheel-dir $(CARGO_TARGET_DIR)/debian clients/python

# The same for a Raspberry Pi (arm64, 64-bit Raspberry Pi OS 12): target/debian/cablebot_<version>_arm64.deb, the
# Phidget backend built in, the same [package.metadata.deb]. The server cross-compiled by Debian sid's rustc and
# its arm64 standard library in a sid root, linked against bookworm's arm64 C library and Phidgets' arm64
# libphidget22 (scripts/arm64-build.sh; the roots are made the first time, then reused), staged stripped with
# libphidget22 and `build`'s hash list; the site is `build`'s (the browser's WASM is the same on every machine).
# Needs root (debootstrap, chroot). Not part of `make test` (the first cross build took 95 min on the busy two-core
# machine, one after a change to the server 3 min): `make test-slow`.
dist-arm64: build $(TOOLS)/.cargo-deb-$(CARGO_DEB_VERSION)
	scripts/arm64-build.sh $(ARM64_BUILD) $(CARGO_TARGET_DIR)/release/hash.txt
	mkdir -p $(CARGO_TARGET_DIR)/debian
	CARGO_TARGET_DIR=$(ARM64_BUILD)/stage cargo deb -p cablebot --no-build --no-strip --target $(ARM64) -o $(CARGO_TARGET_DIR)/debian/
	@ls -l $(CARGO_TARGET_DIR)/debian/cablebot_*_arm64.deb

# ---- tests ----

# The phases after `build` take its release server as it is (each phase is its own make): none there is an error.
NEED_SERVER = test -x $(SERVER) || { echo "no release server at $(SERVER): run make build first" >&2; exit 1; }

# Each phase timed, a table at the end (scripts/timed-phases.sh; docs/PERFORMANCE.md keeps the figures).
test:
	@scripts/timed-phases.sh tools=test-tools fmt=fmt-check clippy=clippy unit=unit wasm=wasm-test build=build \
	  install=install-test "e2e=api-release e2e" python=python-test
	@echo "make test: all checks passed"

# The tools phase makes what installs in seconds or a minute and starts the compiled tools' compile in the
# background; `wasm` waits for the wasm-bindgen CLI (its test runner), `build` for cargo-leptos, `install` for cargo-deb.
test-tools: $(TOOLS)/.wasm32 $(TOOLS)/.wasm-opt libphidget22 end2end/node_modules/.installed $(CHROMIUM) tools-background

fmt-check:
	cargo fmt --all --check

clippy:
	cargo clippy --workspace --all-targets -- -D warnings
	cargo clippy -p cablebot-app --target wasm32-unknown-unknown --no-default-features --features hydrate -- -D warnings
	cargo clippy -p cablebot-shared --target wasm32-unknown-unknown --all-targets -- -D warnings

unit:
	cargo test --workspace
	cargo test -p cablebot --features phidget-double --test phidget_double
# The real libphidget22 is tested through the release build that links it (api-release, tests/phidget_real.rs):
# no debug build of the server with `--features phidget`.

# The browser's build leaves WASM reference types out (.cargo/config.toml, for the split bundle). Built that way,
# a test module makes the test runner's wasm-bindgen fail ("failed to find `__wbindgen_externref_table_alloc`":
# it still runs its externref pass, on a runtime built without it), so the geometry's tests keep the compiler's
# default; the geometry passes no JavaScript values, so the code under test is the same. (That the geometry
# builds with the browser's flags, clippy's WASM pass and the release site show.)
wasm-test: $(TOOLS)/.wasm32 $(TOOLS)/.wasm-bindgen-$(WASM_BINDGEN_VERSION)
	RUSTFLAGS="--cfg erase_components" cargo test -p cablebot-shared --target wasm32-unknown-unknown

# The JSON API's tests again, over HTTP against the release server that `build` made (the one e2e uses). That
# server has the Phidget backend: the test of a build without it ran in `unit`, against the debug build; and its
# start with the real libphidget22 and no boards is tested here (tests/phidget_real.rs).
api-release:
	$(NEED_SERVER)
	CABLEBOT_SERVER=$(SERVER) cargo test -p cablebot --test api -- --skip the_phidget_backend_of_a_build_without_it
	CABLEBOT_SERVER=$(SERVER) cargo test -p cablebot --test phidget_real -- --ignored

# The Debian package (the packaged server, the site `build` made) installed on this machine (as root; skipped
# otherwise), served, with the Phidget backend started too, upgraded, downgraded and purged
# (packaging/test-install.sh). The package's server is the release build that e2e drives.
# Like api-release and e2e it takes the build that is there (`make test` runs each phase as its own make, so a
# dependency on the phony `build` would run the bundle steps again).
install-test: $(TOOLS)/.cargo-deb-$(CARGO_DEB_VERSION)
	$(NEED_SERVER)
	packaging/test-install.sh

# The arm64 package in a bookworm arm64 root under qemu-user-static: apt-get install ./…deb, then the amd64 install
# test's checks there (scripts/test-install-arm64.sh). Takes `make dist-arm64`'s staged build as it is. The root
# is made once (3 min of processor under qemu, 30 min on a busy machine); a run takes 1.5 min. It needs the arm64
# build: in `make test-slow`, not `make test`.
install-test-arm64: $(TOOLS)/.cargo-deb-$(CARGO_DEB_VERSION)
	@test -x $(ARM64_BUILD)/stage/$(ARM64)/release/cablebot || \
	  { echo "no arm64 build in $(ARM64_BUILD)/stage: run make dist-arm64 first" >&2; exit 1; }
	scripts/test-install-arm64.sh $(ARM64_BUILD)

# What is too slow for every `make test` (beside `make bench`): the Raspberry Pi package built, then installed and
# checked in a bookworm arm64 root under emulation.
test-slow:
	@scripts/timed-phases.sh dist-arm64=dist-arm64 test-arm64=install-test-arm64
	@echo "make test-slow: all checks passed"

# The Python client (clients/python) against the release server that `build` made: its pytest suite and every
# lesson notebook (lessons/), in a venv of its own with clients/python/tests/requirements.txt's pinned packages.
# The package is tested from its folder (PYTHONPATH); one test installs it into a clean venv. pytest's exit status
# fails the target, also "no tests collected" (5).
PYTHON_VENV := $(TOOLS)/python-test
$(PYTHON_VENV)/.installed: clients/python/tests/requirements.txt
	test -x $(PYTHON_VENV)/bin/python || python3 -m venv $(PYTHON_VENV)
	$(PYTHON_VENV)/bin/pip install --quiet --disable-pip-version-check -r clients/python/tests/requirements.txt
	@touch $@

python-test: $(PYTHON_VENV)/.installed
	$(NEED_SERVER)
	CABLEBOT_SERVER=$(SERVER) PYTHONPATH=$(ROOT)/clients/python \
	  $(PYTHON_VENV)/bin/python -m pytest -q -p no:cacheprovider clients/python/tests

# Playwright starts the release servers on free ports (the demo one; on the next two, two with a teacher PIN; on
# the next two, one with HTTPS on; on the sixth, one with the simulator's phone, as `make run` serves) and stops
# them afterwards, also when a test fails.
e2e: end2end/node_modules/.installed $(CHROMIUM)
	cd end2end && CABLEBOT_SERVER=$(SERVER) CABLEBOT_SITE_ROOT=$(SITE_ROOT) CHROMIUM=$(CHROMIUM) \
	  CABLEBOT_PORT=$$(python3 $(CURDIR)/end2end/free_ports.py 6) \
	  npx playwright test

bench: bench-geometry bench-reactive bench-fk bench-load bench-programs bench-platform bench-web

bench-geometry:
	cargo bench -p cablebot-shared --bench geometry -- --warm-up-time 1 --measurement-time 3

# The program checker (with the causality analysis) and one instant of the machine, for the examples and a generated
# 2 000-statement program (issue 28).
bench-reactive:
	cargo bench -p cablebot-shared --bench programs -- --warm-up-time 1 --measurement-time 3

# numpy and scipy from PyPI into tools/venv, at the versions of benches/requirements.txt.
VENV := $(TOOLS)/venv
$(VENV)/.installed: benches/requirements.txt
	test -x $(VENV)/bin/python || python3 -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --disable-pip-version-check -r benches/requirements.txt
	@touch $@

# The `shared` forward kinematics against scipy's least_squares and the three-cable closed form.
bench-fk: $(VENV)/.installed
	cargo build --release -p cablebot-benches --bin fk_batch
	$(VENV)/bin/python benches/fk_side_by_side.py --fk-batch $(CARGO_TARGET_DIR)/release/fk_batch

# 40 clients on the event stream and 10 mixed commands per second for 60 s against the release server.
bench-load: build
	cargo build --release -p cablebot-benches --bin loadgen
	$(CARGO_TARGET_DIR)/release/loadgen --server $(SERVER) --clients 40 --rate 10 --seconds 60

# A program's button from a second client: press sent → the instant that heard it (the line braked), with 40
# more clients on the event stream.
bench-programs: build
	cargo build --release -p cablebot-benches --bin program_abort
	$(CARGO_TARGET_DIR)/release/program_abort --server $(SERVER) --rounds 50 --clients 40

# The obstacle stop: a knock from a WebSocket phone to the motion_stopped event, 100 bumps, alone and with 40
# other event-stream clients, against the release server.
bench-platform: build
	CABLEBOT_SERVER=$(SERVER) cargo test -p cablebot --test platform -- --ignored --nocapture bench_

# What a phone feels: the Control page cold and warm under Chrome's "Slow 4G" preset with the CPU 4x slower
# (Playwright over the DevTools protocol), then 30 simultaneous cold loads of the page and its bundle.
bench-web: build end2end/node_modules/.installed $(CHROMIUM)
	CHROMIUM=$(CHROMIUM) node benches/web/cold_load.mjs --server $(SERVER) --site-root $(SITE_ROOT) --runs 5
	node benches/web/cold_loads.mjs --server $(SERVER) --site-root $(SITE_ROOT) --clients 30 --rounds 5

clean:
	cargo clean
	rm -rf $(TOOLS) end2end/node_modules end2end/screenshots end2end/test-results
