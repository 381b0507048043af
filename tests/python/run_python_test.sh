#!/usr/bin/env bash
# run_python_test.sh api|notebook MODULE_DIR PYTHON FILE: runs the Python
# tests (FILE, unittest) or executes the notebook FILE with the module in
# MODULE_DIR on the path. Skips (tests/../scripts/skip-test.sh) where the
# module was not built or what the test needs is missing.
set -euo pipefail
kind=$1 module_dir=$2 python=$3 file=$4
source "$(dirname "$0")/../../scripts/skip-test.sh"

[[ -n $module_dir ]] || skip "the Python module was not built (needs Debian's python3-dev and pybind11-dev)"
for module in numpy pandas; do
  "$python" -c "import $module" 2>/dev/null || skip "$python has no $module (Debian's python3-$module)"
done
export PYTHONPATH=$module_dir${PYTHONPATH:+:$PYTHONPATH}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
case $kind in
  api)
    cd "$work"
    exec "$python" "$file" -v
    ;;
  notebook)
    "$python" -c "import matplotlib, nbconvert, ipykernel" 2>/dev/null ||
      skip "$python lacks matplotlib, nbconvert or ipykernel (Debian's python3-matplotlib, jupyter-nbconvert, python3-ipykernel)"
    export COTRANSPORT_NOTEBOOK_OUT=$work/out
    "$python" -m nbconvert --to notebook --execute --ExecutePreprocessor.timeout=300 \
      --ExecutePreprocessor.kernel_name=python3 --output-dir "$work" "$file"
    ;;
esac
