#!/usr/bin/env bash
# The version matrix: a Debian root filesystem per release, built with debootstrap inside the clone
# (build/roots/<suite>/, nothing cached elsewhere), and the test suite run in it with chroot.
#
#   scripts/matrix.sh root  SUITE        build build/roots/SUITE (once; a stamp marks it complete)
#   scripts/matrix.sh test  SUITE [ARGS] run pytest ARGS in the root; junit XML -> build/matrix/SUITE.xml
#   scripts/matrix.sh shell SUITE [CMD]  run CMD (default bash) in the root, with the clone at /skyshade
#   scripts/matrix.sh umount SUITE       undo any bind mount left by an interrupted run
#
# SUITE is a Debian code name: trixie (Debian 13: QGIS 3.40 LTR) or forky (testing: QGIS 3.44).
# Every package comes from Debian (Numba too: on 13 and later Debian's python3-numba matches its
# NumPy); only pytest-qgis comes from pip, into a --system-site-packages venv in the root, /opt/venv.
# Needs root (debootstrap, mount, chroot). The clone is bind-mounted at /skyshade; a bind mount is
# not recursive, so the root does not see itself there.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
MIRROR="${DEBIAN_MIRROR:-http://deb.debian.org/debian}"
PYTEST_QGIS="${PYTEST_QGIS:-pytest-qgis==5.0.2}"
# the Makefile's Dask pins (tests/test_cluster.py, the command line's --workers/--scheduler)
DASK="${DASK:-dask[array]==2024.12.1 distributed==2024.12.1}"
# python3-setuptools: tests/test_cli.py's `pip install --no-build-isolation .`; python3-xarray,
# python3-rioxarray: the API on DataArrays (tests/test_api_xarray.py); proj-bin: in a venv
# pyproj finds PROJ's data (/usr/share/proj) only through the proj program (Debian 13:
# "Valid PROJ data directory not found" otherwise)
PACKAGES="qgis python3-qgis qgis-providers python3-gdal gdal-bin python3-numpy python3-numba
          python3-pytest python3-hypothesis python3-venv python3-pip python3-setuptools
          python3-xarray python3-rioxarray proj-bin
          ca-certificates git make
          xvfb xauth fonts-dejavu-core"

cmd="${1:?usage: matrix.sh root|test|shell|umount SUITE}"
suite="${2:?usage: matrix.sh $cmd SUITE}"
shift 2
case "$suite" in *[!a-z]*) echo "not a Debian code name: $suite" >&2; exit 2;; esac
target="$ROOT/build/roots/$suite"
stamp="$target/.skyshade-root-stamp"
export DEBIAN_FRONTEND=noninteractive LC_ALL=C.UTF-8
# debootstrap and chroot live in /usr/sbin, which a non-login or minimal PATH may lack
export PATH="$PATH:/usr/sbin:/sbin"

need_root() {
    if [ "$(id -u)" != 0 ]; then echo "matrix.sh $cmd needs root (debootstrap, mount, chroot)" >&2; exit 2; fi
}

mounted() { mountpoint -q "$1"; }

mount_all() {
    mkdir -p "$target/proc" "$target/dev" "$target/sys" "$target/skyshade"
    mounted "$target/proc" || mount -t proc proc "$target/proc"
    mounted "$target/dev" || mount --bind /dev "$target/dev"
    mounted "$target/dev/pts" || mount --bind /dev/pts "$target/dev/pts" 2>/dev/null || true
    mounted "$target/skyshade" || mount --bind "$ROOT" "$target/skyshade"
    # build/qgis holds the plugin link qgis_process loads (tests/conftest.py): the root's own,
    # so that the host's link (to the host's path of the clone) and this one never collide
    mkdir -p "$ROOT/build/qgis" "$target/var/lib/skyshade-qgis"
    mounted "$target/skyshade/build/qgis" ||
        mount --bind "$target/var/lib/skyshade-qgis" "$target/skyshade/build/qgis"
}

umount_all() {
    local m
    for m in skyshade/build/qgis skyshade dev/pts dev sys proc; do
        if [ -d "$target/$m" ] && mounted "$target/$m"; then umount "$target/$m" || umount -l "$target/$m"; fi
    done
}

# The host's network settings the root needs: name resolution, the locally added CA certificates
# (a TLS-intercepting egress proxy signs with them) and pip's configuration (index, certificate).
copy_host_config() {
    cp -L /etc/resolv.conf "$target/etc/resolv.conf" 2>/dev/null || true
    mkdir -p "$target/usr/local/share/ca-certificates"
    if [ -d /usr/local/share/ca-certificates ]; then
        cp -rL /usr/local/share/ca-certificates/. "$target/usr/local/share/ca-certificates/"
    fi
    [ -f /etc/pip.conf ] && cp -L /etc/pip.conf "$target/etc/pip.conf"
    if [ -f "${HOME:-/root}/.config/pip/pip.conf" ]; then
        mkdir -p "$target/root/.config/pip"
        cp -L "${HOME:-/root}/.config/pip/pip.conf" "$target/root/.config/pip/pip.conf"
    fi
    # apt settings that matter offline-ish (snapshot mirrors, date checks); harmless otherwise
    for f in /etc/apt/apt.conf.d/99artifact-registry; do
        [ -f "$f" ] && cp -L "$f" "$target/etc/apt/apt.conf.d/"
    done
    return 0
}

# Only pip's own settings travel into the chroot (index, certificate, timeout); PIP_FIND_LINKS and
# the like name host folders that the root does not have.
pip_env() {
    local v
    for v in PIP_INDEX_URL PIP_EXTRA_INDEX_URL PIP_TRUSTED_HOST PIP_DEFAULT_TIMEOUT PIP_CERT; do
        if [ -n "${!v:-}" ]; then printf '%s=%s\n' "$v" "${!v}"; fi
    done
}

build_root() {
    need_root
    if [ -f "$stamp" ]; then echo "root $suite: ready ($target)"; return 0; fi
    command -v debootstrap >/dev/null || {
        apt-get update && apt-get install -y --no-install-recommends debootstrap
    }
    local t0=$SECONDS script=""
    # An older debootstrap has no script for a newer code name; Debian's newer suites all use sid's.
    [ -e "/usr/share/debootstrap/scripts/$suite" ] || script=/usr/share/debootstrap/scripts/sid
    trap umount_all EXIT
    umount_all
    if [ ! -f "$target/.debootstrap-done" ]; then
        rm -rf "$target"
        mkdir -p "$target"
        debootstrap --variant=minbase --components=main "$suite" "$target" "$MIRROR" $script
        touch "$target/.debootstrap-done"
    fi
    echo "root $suite: debootstrap took $((SECONDS - t0)) s"
    copy_host_config
    mount_all
    chroot "$target" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin DEBIAN_FRONTEND=noninteractive \
        LC_ALL=C.UTF-8 bash -euc "
        apt-get update
        apt-get install -y --no-install-recommends $(echo $PACKAGES)
        update-ca-certificates
        apt-get clean
        python3 -m venv --system-site-packages /opt/venv
        numpy_version=\$(python3 -c 'import numpy; print(numpy.__version__)')
        env $(pip_env | tr '\n' ' ') PIP_DISABLE_PIP_VERSION_CHECK=1 \
            /opt/venv/bin/python -m pip install '$PYTEST_QGIS' $DASK \"numpy==\$numpy_version\"
        /opt/venv/bin/python -c 'import numpy, numba, pytest_qgis, distributed, sys; \
            ok = numpy.__file__.startswith(\"/usr/lib/python3/dist-packages/\"); \
            sys.exit(0 if ok else \"pip replaced Debian numpy: \" + numpy.__file__)'
    "
    umount_all
    trap - EXIT
    echo "$((SECONDS - t0))" > "$stamp"
    echo "root $suite: built in $((SECONDS - t0)) s"
}

in_root() {
    need_root
    [ -f "$stamp" ] || { echo "root $suite is not built: scripts/matrix.sh root $suite" >&2; exit 2; }
    trap umount_all EXIT
    mount_all
    local rc=0
    chroot "$target" /usr/bin/env -i PATH=/opt/venv/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root \
        LC_ALL=C.UTF-8 QT_QPA_PLATFORM=offscreen NUMBA_CACHE_DIR=/var/cache/skyshade-numba \
        SKYSHADE_MATRIX="$suite" CI="${CI:-}" "$@" || rc=$?
    umount_all
    trap - EXIT
    return $rc
}

case "$cmd" in
    root) build_root ;;
    test)
        mkdir -p "$ROOT/build/matrix"
        in_root bash -c 'cd /skyshade && exec python -m pytest -p no:cacheprovider "$@"' pytest \
            --junitxml="/skyshade/build/matrix/$suite.xml" "$@"
        ;;
    shell) if [ $# = 0 ]; then set -- bash; fi; in_root "$@" ;;
    umount) need_root; umount_all ;;
    *) echo "unknown command: $cmd" >&2; exit 2 ;;
esac
