#!/usr/bin/env bash
# The version is stated once (project(VERSION)); everything that prints it agrees.
#   test_version.sh VERSION CHANGELOG.md INTENTGUIDE_CLI [package.xml]
set -euo pipefail
version=$1
top=$(grep -m1 -E '^## [0-9]+\.[0-9]+\.[0-9]+' "$2" | awk '{print $2}')
[[ "$top" == "$version" ]] || { echo "FAIL: CHANGELOG.md's top entry is '$top', project(VERSION) is $version"; exit 1; }
printed=$("$3" --version)
[[ "$printed" == "intentguide $version" ]] || { echo "FAIL: intentguide --version printed '$printed'"; exit 1; }
if [[ -n "${4:-}" && -f "$4" ]]; then
  grep -q "<version>$version</version>" "$4" || { echo "FAIL: $4 does not say $version"; exit 1; }
fi
echo "version $version: CHANGELOG.md, --version${4:+, package.xml} agree"
