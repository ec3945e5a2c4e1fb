#!/usr/bin/env bash
# Converts the Stanford bunny from the npm package `bunny` (version 1.0.1, public domain, by
# Mikola Lysenko; the mesh is from the Stanford 3D Scanning Repository) into data/meshes/bunny.obj.
# The package's tarball is checked against its published sha512 before use, and the OBJ header
# records where it came from. Needs npm and node (Debian: apt-get install npm).
#   bash data/scripts/fetch_bunny.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
VERSION=1.0.1
INTEGRITY="sha512-KsMt755E0AVYjeUnQeOPtVNGuDLiWjJ6VIoyywLmVx5R6QliuL5AS0X/gi+ORDDlBZfOaDBAqdqCv5XAlF9tCQ=="
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$work" && npm pack "bunny@$VERSION" --silent > /dev/null)
tarball="$work/bunny-$VERSION.tgz"
got="sha512-$(openssl dgst -sha512 -binary "$tarball" | base64 -w0)"
if [ "$got" != "$INTEGRITY" ]; then
  echo "fetch_bunny: bunny-$VERSION.tgz has integrity $got, expected $INTEGRITY" >&2
  exit 1
fi
tar -xzf "$tarball" -C "$work"
out=data/meshes/bunny.obj
node - "$work/package" "$out.tmp" "$VERSION" "$INTEGRITY" <<'JS'
const [pkgDir, out, version, integrity] = process.argv.slice(2);
const fs = require('fs');
const bunny = require(pkgDir);
const lines = [
  '# The Stanford bunny (Stanford 3D Scanning Repository), as packaged in the npm package',
  `# bunny@${version} by Mikola Lysenko, licence: Public Domain (package.json "license").`,
  `# Tarball integrity ${integrity}.`,
  '# Converted by data/scripts/fetch_bunny.sh: positions and triangles unchanged (y up, faces',
  '# counter-clockwise seen from outside); OBJ indices count from 1.',
  `# ${bunny.positions.length} vertices, ${bunny.cells.length} triangles.`,
];
for (const p of bunny.positions) lines.push(`v ${p[0]} ${p[1]} ${p[2]}`);
for (const c of bunny.cells) lines.push(`f ${c[0] + 1} ${c[1] + 1} ${c[2] + 1}`);
fs.writeFileSync(out, lines.join('\n') + '\n');
JS
mv "$out.tmp" "$out"
echo "fetch_bunny: wrote $out"
