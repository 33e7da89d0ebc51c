#!/usr/bin/env bash
# Builds Debian's cpp-httplib, the very version installed, with ThreadSanitizer, into
# DIR/libcpp-httplib.so.0.11, for scripts/sanitize.sh thread to put first on the library
# path. Debian's build is not instrumented, and TSan cannot see synchronisation it does
# not instrument: each function-local static std::regex that httplib builds on the first
# request (the request line's, for one) is read by the next request's thread after an
# inline guard check TSan never sees, which it reports as a race inside the library.
#   usage: scripts/tsan-httplib.sh DIR
# The source comes from Debian's archive through apt (signed, checksummed), with a
# private sources list and cache under DIR: the machine's apt configuration is untouched.
#   env: QUADGRASP_DEBIAN_MIRROR (default http://deb.debian.org)
set -euo pipefail
dir=$(realpath -m "${1:?usage: scripts/tsan-httplib.sh DIR}")
mirror=${QUADGRASP_DEBIAN_MIRROR:-http://deb.debian.org}
version=$(dpkg-query -W -f='${Version}' libcpp-httplib0.11)
if [[ -f "$dir/libcpp-httplib.so.0.11" && "$(cat "$dir/version" 2>/dev/null)" == "$version" ]]; then
  echo "tsan-httplib: $dir/libcpp-httplib.so.0.11 ($version) is built"
  exit 0
fi
rm -rf "$dir" && mkdir -p "$dir/apt/lists/partial" "$dir/apt/cache" "$dir/source"
keyring=/usr/share/keyrings/debian-archive-keyring.gpg
codename=$(. /etc/os-release && echo "$VERSION_CODENAME")
cat > "$dir/apt/sources.list" <<EOF
deb-src [signed-by=$keyring] $mirror/debian $codename main
deb-src [signed-by=$keyring] $mirror/debian-security $codename-security main
EOF
apt_options=(-o "Dir::Etc::SourceList=$dir/apt/sources.list" -o "Dir::Etc::SourceParts=/dev/null"
             -o "Dir::State::Lists=$dir/apt/lists" -o "Dir::Cache=$dir/apt/cache")
apt-get "${apt_options[@]}" -qq update
(cd "$dir/source" && apt-get "${apt_options[@]}" -qq source --download-only "cpp-httplib=$version")

# Unpack as dpkg-source would (it is in dpkg-dev, which the project does not need).
cd "$dir/source"
tar xf cpp-httplib_*.orig.tar.*
tar xf cpp-httplib_*.debian.tar.*
tree=$(find . -maxdepth 1 -mindepth 1 -type d ! -name debian | head -n 1)
if [[ -f debian/patches/series ]]; then
  grep -v '^\s*\(#\|$\)' debian/patches/series | while read -r patch _; do
    patch -s -d "$tree" -p1 < "debian/patches/$patch"
  done
fi
python3 "$tree/split.py" -o "$dir/split" > /dev/null
# The header that built it must be the one the project compiles against.
if ! cmp -s "$dir/split/httplib.h" /usr/include/httplib.h; then
  echo "tsan-httplib: the rebuilt httplib.h differs from /usr/include/httplib.h" >&2
  exit 1
fi

# Debian's flags (debian/rules adds CPPHTTPLIB_USE_POLL), with TSan and -O1 -g.
g++ -std=c++17 -O1 -g -fPIC -shared -fsanitize=thread -DCPPHTTPLIB_USE_POLL \
  -I"$dir/split" $(pkg-config --cflags cpp-httplib) "$dir/split/httplib.cc" \
  -Wl,-soname,libcpp-httplib.so.0.11 -o "$dir/libcpp-httplib.so.0.11" \
  $(pkg-config --libs-only-l openssl zlib libbrotlidec libbrotlienc) -pthread
echo "$version" > "$dir/version"
echo "tsan-httplib: built $dir/libcpp-httplib.so.0.11 ($version)"
