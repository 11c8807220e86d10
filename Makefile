# SkyShade developer targets. Every target installs what it needs (Debian 12 / QGIS 3.22):
#   make venv    apt packages when missing, then .venv (Numba, pytest, pytest-qgis)
#   make demo    render data/ DEMs with every skyshade algorithm -> build/demo/
#   make test    the test suite without the slow cases (every behaviour; minutes); PYTEST_ARGS="-k ..."
#   make test-slow  only the slow cases (scale, cluster, cold compilation, installs; what make test leaves)
#   make test-all   everything in one run (= make test + make test-slow; CI runs those two)
#   make test-matrix  the suite on QGIS 3.22 (host), 3.40 and 3.44 (Debian roots) -> README table
#   make bench   timings (qgis_process, core), time-vs-error chart with peers, paper figures -> help/
#   make screenshots  dialogs and styled outputs from QGIS under Xvfb -> help/images/
#   make model   regenerate help/relief_composite.model3 (scripts/make_model.py)
#   make rsun-compare  r.sun with SkyShade's and r.horizon's horizons (grass-core) -> help/horizon.html
#   make umep-bench  SKY_VIEW_COSINE beside UMEP's SVF (umepr into build/umepr) -> help/horizon.html
#   make translations  i18n/skyshade_<locale>.ts from the tr() strings, .qm by lrelease (LOCALES=de)
#   make zip     dist/skyshade-<version>.zip for Plugins > Install from ZIP
#   make deploy  copy the plugin into the default QGIS profile (QGIS_PLUGINS_DIR=...)
#   make clean   build/, dist/, caches; `make distclean` also removes .venv

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help

ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
SYS_PYTHON := /usr/bin/python3
VENV := $(ROOT)/.venv
VENV_PYTHON := $(VENV)/bin/python
STAMP := $(VENV)/.skyshade-venv-stamp
BUILD := $(ROOT)/build

# python3-xarray, python3-rioxarray: the API on (rio)xarray DataArrays (tests/test_api_xarray.py;
# Debian 12's keep NumPy 1.24)
APT_PACKAGES := qgis python3-qgis qgis-providers python3-gdal gdal-bin python3-numpy \
                python3-hypothesis python3-venv python3-setuptools python3-xarray \
                python3-rioxarray proj-bin ca-certificates git
# `make screenshots` starts QGIS desktop on a virtual X display
SCREENSHOT_APT_PACKAGES := xvfb fonts-dejavu-core
# Dask for `skyshade ... --workers/--scheduler` and tests/test_cluster.py (scripts/matrix.sh
# installs the same pins in the Debian roots). Dask 2024.12.1: Python >= 3.10 (3.13 listed) and
# NumPy >= 1.24 with no upper bound, so the same pins install beside Debian 12's NumPy 1.24 /
# Python 3.11 and Debian 13's NumPy 2.2 / Python 3.13 (the numpy== pin keeps the system's NumPy)
PIP_PACKAGES := numba==0.68.1 pytest==8.3.5 pytest-qgis==5.0.2 "dask[array]==2024.12.1" \
                distributed==2024.12.1
QGIS_PLUGINS_DIR ?= $(HOME)/.local/share/QGIS/QGIS3/profiles/default/python/plugins
PYTEST_ARGS ?=
export PYTEST_ARGS
# Debian code names of the matrix's root filesystems (build/roots/<name>, made by debootstrap):
# trixie = Debian 13 (QGIS 3.40 LTR), forky = testing (QGIS 3.44)
MATRIX_SUITES ?= trixie forky
MATRIX_FLAGS ?= --readme

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
export DEBIAN_FRONTEND := noninteractive
export NUMBA_CACHE_DIR := $(BUILD)/numba-cache
export QT_QPA_PLATFORM := offscreen
export PIP_DISABLE_PIP_VERSION_CHECK := 1

# Install the Debian packages named in $(1) that are not installed yet.
define apt_install
missing=""; \
for p in $(1); do \
  dpkg-query -W -f='$${db:Status-Status}' "$$p" 2>/dev/null | grep -qx installed || missing="$$missing $$p"; \
done; \
if [ -n "$$missing" ]; then \
  echo "Installing Debian packages:$$missing"; \
  $(SUDO) apt-get update; \
  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$missing; \
fi
endef

.PHONY: help venv demo test test-fast test-slow test-all test-matrix bench zip deploy clean distclean \
        readme-image screenshots model translations rsun-compare umep-bench

help:
	@sed -n '2,15p' $(ROOT)/Makefile | sed 's/^# \{0,1\}//'

venv: $(STAMP)

$(STAMP): $(ROOT)/Makefile
	@$(call apt_install,$(APT_PACKAGES))
	$(SYS_PYTHON) -m venv --system-site-packages $(VENV)
	@numpy_version=$$($(SYS_PYTHON) -c 'import numpy; print(numpy.__version__)'); \
	echo "Pinning numpy==$$numpy_version (Debian's; pip must never replace it)"; \
	$(VENV_PYTHON) -m pip install $(PIP_PACKAGES) "numpy==$$numpy_version"
	$(VENV_PYTHON) -c 'import numpy, numba, pytest_qgis, sys; \
	ok = numpy.__file__.startswith("/usr/lib/python3/dist-packages/"); \
	print("numpy", numpy.__version__, numpy.__file__, "| numba", numba.__version__); \
	sys.exit(0 if ok else "pip replaced Debian numpy: " + numpy.__file__)'
	touch $@

demo: $(STAMP)
	$(VENV_PYTHON) $(ROOT)/scripts/demo.py

# `make test` deselects the tests marked slow (pytest.ini: over 10 s each: the scale and cluster
# runs, cold Numba compilation, pip installs); `make test-slow` runs just those, so that the two
# together are `make test-all`, the whole suite. CI (.ci/run) runs both, then the matrix.
test: $(STAMP)
	cd $(ROOT) && $(VENV_PYTHON) -m pytest -m "not slow" $(PYTEST_ARGS)

test-fast: test

test-slow: $(STAMP)
	@$(call apt_install,grass-core)
	cd $(ROOT) && $(VENV_PYTHON) -m pytest -m slow $(PYTEST_ARGS)

test-all: $(STAMP)
	@$(call apt_install,grass-core)
	cd $(ROOT) && $(VENV_PYTHON) -m pytest $(PYTEST_ARGS)

# The suite on the host's QGIS and in a Debian root per MATRIX_SUITES (built inside build/roots
# on first use; needs root or sudo for debootstrap, mount and chroot), then the versions table
# (stdout, build/matrix/table.md and, with MATRIX_FLAGS=--readme, the README). Fails when any
# version's suite fails. PYTEST_ARGS applies to every run.
test-matrix: $(STAMP)
	$(SYS_PYTHON) $(ROOT)/scripts/test_matrix.py --host-python $(VENV_PYTHON) \
	  --suites $(MATRIX_SUITES) $(MATRIX_FLAGS)

# The toolbox dialog of every algorithm and its styled output, from a real QGIS desktop
# under Xvfb; Big Tujunga previews when `make demo` has run. Commit the PNGs in help/images/.
screenshots: $(STAMP)
	@$(call apt_install,$(SCREENSHOT_APT_PACKAGES))
	VENV=$(VENV) $(SYS_PYTHON) $(ROOT)/scripts/screenshots.py --out $(ROOT)/help/images

# The example model of the help, written by the QGIS API (tests/test_model.py checks the copy);
# QT_HASH_SEED=0 keeps the XML attributes in one order, so a rewrite diffs only what changed.
model:
	QT_HASH_SEED=0 $(SYS_PYTHON) $(ROOT)/scripts/make_model.py --out $(ROOT)/help/relief_composite.model3

bench: $(STAMP)
	$(VENV_PYTHON) $(ROOT)/scripts/bench.py

# r.sun fed with SkyShade's HORIZONS_GRASS and with r.horizon's maps on Big Tujunga
# (scripts/rsun_compare.py); GRASS is Debian's grass-core. test-slow's r.sun case needs it too.
rsun-compare: $(STAMP)
	@$(call apt_install,grass-core)
	$(VENV_PYTHON) $(ROOT)/scripts/rsun_compare.py

# SKY_VIEW_COSINE beside UMEP's sky-view factor on Delft (scripts/umep_bench.py): umepr's wheel
# without its dependencies (its Rust core runs on Debian's NumPy), in build/umepr only
UMEPR_VERSION := 0.0.1b61
umep-bench: $(STAMP)
	$(VENV_PYTHON) -m pip download --no-deps -d $(ROOT)/build/wheels umepr==$(UMEPR_VERSION)
	$(VENV_PYTHON) -m pip install --no-deps --upgrade --target $(ROOT)/build/umepr \
	  $(ROOT)/build/wheels/umepr-$(UMEPR_VERSION)-*.whl
	$(VENV_PYTHON) $(ROOT)/scripts/umep_bench.py

translations:
	$(SYS_PYTHON) $(ROOT)/scripts/update_translations.py $(LOCALES)

zip:
	@$(call apt_install,python3 git)
	$(SYS_PYTHON) $(ROOT)/scripts/build_zip.py --out-dir $(ROOT)/dist

deploy:
	@$(call apt_install,python3 git)
	$(SYS_PYTHON) $(ROOT)/scripts/build_zip.py --deploy "$(QGIS_PLUGINS_DIR)"

# The README's pictures, from the demo's Big Tujunga rendering: as QGIS draws it (the .qml's
# fixed stretch, nodata transparent) and the percentile contrast stretch.
readme-image: demo
	mkdir -p $(ROOT)/help/images
	cp $(BUILD)/demo/bigtujunga_srtm1_utm11n_30m_horizon.png $(ROOT)/help/images/bigtujunga_horizon.png
	cp $(BUILD)/demo/bigtujunga_srtm1_utm11n_30m_horizon_contrast.png \
	  $(ROOT)/help/images/bigtujunga_horizon_contrast.png

clean:
	@if [ -d $(BUILD)/roots ]; then for r in $(BUILD)/roots/*/; do \
	  $(SUDO) bash $(ROOT)/scripts/matrix.sh umount "$$(basename "$$r")"; done; fi
	@if grep -q " $(BUILD)/roots/" /proc/mounts; then \
	  echo "still mounted under $(BUILD)/roots: not removing build/" >&2; exit 1; fi
	$(SUDO) rm -rf --one-file-system $(BUILD) $(ROOT)/dist $(ROOT)/.pytest_cache $(ROOT)/.qgis-settings
	find $(ROOT) -path $(VENV) -prune -o -path $(ROOT)/.git -prune -o \
	  \( -name __pycache__ -type d -prune -exec rm -rf {} + \) -o \
	  \( \( -name '*.pyc' -o -name '*.nbi' -o -name '*.nbc' \) -type f -exec rm -f {} + \)

distclean: clean
	rm -rf $(VENV)
