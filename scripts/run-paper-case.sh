#!/usr/bin/env bash
# README command 1: install what is missing, build, and simulate the shipped paper case.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=runs/paper-60kmh
rm -rf "$out"
build/wheeltrack simulate data/cases/paper-60kmh.toml --out "$out" --report
