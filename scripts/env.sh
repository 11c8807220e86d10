# Source me:  . scripts/env.sh   (bash or any POSIX shell, from the checkout's root)
#
# Sets up the environment for running SkyShade through qgis_process by hand:
#   QT_QPA_PLATFORM=offscreen, QGIS_PLUGINPATH=build/qgis/plugins (a `skyshade` symlink to this
#   checkout), QGIS_CUSTOM_CONFIG_PATH=build/qgis/config, PYTHONPATH=<.venv site-packages> (Numba),
#   NUMBA_CACHE_DIR=build/numba-cache and QGIS_PROCESS=/usr/bin/qgis_process.bin,
# and enables the plugin in that profile. Then for example:
#   "$QGIS_PROCESS" run skyshade:horizon --INPUT=data/delft_ahn3_dsm_1m.tif --BAND=1 --OUTPUT=/tmp/v.tif
# Run `make venv` first. The logic lives in scripts/qgisenv.py (shared with the demo and the tests).
if [ -n "${BASH_SOURCE:-}" ]; then
    _skyshade_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
else
    _skyshade_root=$(pwd)
fi
_skyshade_exports=$(VENV="${VENV:-$_skyshade_root/.venv}" /usr/bin/python3 "$_skyshade_root/scripts/qgisenv.py" --shell) || {
    echo "scripts/env.sh: could not set up the QGIS environment (run \`make venv\` first)" >&2
    unset _skyshade_root _skyshade_exports
    return 1 2>/dev/null || exit 1
}
eval "$_skyshade_exports"
unset _skyshade_root _skyshade_exports
