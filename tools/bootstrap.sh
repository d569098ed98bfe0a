#!/usr/bin/env bash
# Installs fxtruth's Debian 12 packages (when missing), then configures and builds with Ninja.
# Used by both README commands; a quick no-op when everything is already there. `--tests` also
# sets up what only the test suite needs (a browser, a local Slurm, the Python venv of the FLIP
# parity test).
set -euo pipefail
cd "$(dirname "$0")/.."

with_tests=0
for arg in "$@"; do
  case "$arg" in
    --tests) with_tests=1 ;;
    *) echo "bootstrap: unknown option '$arg' (known: --tests)" >&2; exit 2 ;;
  esac
done

PACKAGES=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libembree-dev
  libopenimageio-dev openimageio-tools libopencv-core-dev
  libopenexr-dev
  libglm-dev
  libvulkan-dev mesa-vulkan-drivers vulkan-tools vulkan-validationlayers
  glslang-dev glslang-tools
  libtinygltf-dev libstb-dev
  libcli11-dev nlohmann-json3-dev libtbb-dev libfmt-dev libspdlog-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-venv python3-pip
  libjs-vega
)
# Only the test suite needs these: a real headless browser for the report test (tests/report/)
# and a single-node Slurm for the scheduler test (tests/scaleout/).
TEST_PACKAGES=(
  chromium chromium-driver python3-selenium
  slurm-wlm munge
)
((with_tests)) && PACKAGES+=("${TEST_PACKAGES[@]}")

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  if [[ $(id -u) -ne 0 ]]; then
    echo "bootstrap: missing Debian packages (run as root to install): ${missing[*]}" >&2
    exit 1
  fi
  echo "bootstrap: installing ${#missing[@]} Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Python side, tests only, in a venv: NVIDIA's flip-evaluator 1.7 (and numpy, for its API) for
# the FLIP parity test of metrics/ (tests/metrics/run_flip_evaluator.py), and pandas for the
# check that a run's tables load as a researcher loads them (tests/pipeline/check_tables.py).
pyenv=build/pyenv
if ((with_tests)) && ! "$pyenv/bin/python" -c 'import importlib.metadata as m, numpy, flip_evaluator, pandas
assert m.version("flip-evaluator") == "1.7" and m.version("pandas") == "3.1.1"' 2>/dev/null; then
  echo "bootstrap: installing flip-evaluator 1.7 and pandas 3.1.1 into $pyenv"
  python3 -m venv "$pyenv"
  "$pyenv/bin/pip" install -q --disable-pip-version-check flip-evaluator==1.7 numpy==2.4.6 pandas==3.1.1
fi

preset="${FXTRUTH_PRESET:-release}"
if [[ ! -f "build/$preset/build.ninja" ]]; then
  cmake --preset "$preset"
fi
cmake --build --preset "$preset" -j "${FXTRUTH_JOBS:-2}"
