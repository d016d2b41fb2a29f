#!/bin/sh
# check_rooms.sh - the rooms of src/ from their object files (issue 13, "done when"): builds the
# call graph between the files of src/ (nm: a file calls another when it references a symbol
# the other defines) and fails on
#   - a call circle between files (A calls B and B calls A, or a longer cycle), except the
#     known circles of the rooms file, which are reported (and fail once they are gone);
#   - a stage room (the rooms file) that calls a function of the public API (a function
#     declared in include/*.h and defined in src/).
# Prints every call between files with the symbols, grouped by file.
#
#   .ci/check_rooms.sh [-r ROOMS] [-s SRC_DIR] [-i INCLUDE_DIR] [-q] BUILD_DIR | OBJECT...
#
# BUILD_DIR: a build tree of the project (its objects of src/: CMakeFiles/msd_*_objects.dir);
# or object files and directories of them. A file's room is its path after the last "src/"
# without ".o" (src/urdf/lexer.c.o: urdf/lexer.c); an object whose source is not in SRC_DIR
# (default: src/ beside this script's directory) is stale and ignored. ROOMS defaults to
# .ci/rooms.txt, INCLUDE_DIR to include/. NM (environment) is the nm to run (default nm).
# -q prints only the findings and the summary. Writes nothing but its own temporary directory.
# Exit status: 0 clean, 1 findings, 2 usage or tool error.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
rooms=$here/rooms.txt
src=$root/src
inc=$root/include
quiet=0
nm=${NM:-nm}
while [ $# -gt 0 ]; do
  case "$1" in
    -r) rooms=$2; shift 2 ;;
    -s) src=$2; shift 2 ;;
    -i) inc=$2; shift 2 ;;
    -q) quiet=1; shift ;;
    -*) echo "check_rooms.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || { echo "usage: check_rooms.sh [-r ROOMS] [-s SRC_DIR] [-i INCLUDE_DIR] [-q] BUILD_DIR | OBJECT..." >&2; exit 2; }
[ -f "$rooms" ] || { echo "check_rooms.sh: no rooms file $rooms" >&2; exit 2; }
[ -d "$inc" ] || { echo "check_rooms.sh: no include directory $inc" >&2; exit 2; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/check_rooms.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM

# ---- the objects ----
: >"$tmp/objects"
for a in "$@"; do
  if [ -f "$a" ]; then
    echo "$a" >>"$tmp/objects"
  elif [ -d "$a" ] && [ -d "$a/CMakeFiles" ]; then
    # a build tree: the library's object libraries
    find "$a/CMakeFiles" -path '*/msd_*_objects.dir/*' -name '*.o' | sort >>"$tmp/objects"
  elif [ -d "$a" ]; then
    find "$a" -name '*.o' | sort >>"$tmp/objects"
  else
    echo "check_rooms.sh: $a: no such file or directory" >&2
    exit 2
  fi
done

# symbols: "D room symbol" (defined, global) and "U room symbol" (referenced)
: >"$tmp/symbols"
: >"$tmp/stale"
count=0
while IFS= read -r o; do
  case "$o" in
    */src/*) room=${o##*/src/} ;;
    *) echo "check_rooms.sh: $o is not under a src/ directory" >&2; exit 2 ;;
  esac
  room=${room%.o}
  if [ ! -f "$src/$room" ]; then
    echo "$room" >>"$tmp/stale"
    continue
  fi
  count=$((count + 1))
  "$nm" -P -g "$o" >"$tmp/nm.out" 2>"$tmp/nm.err" || { echo "check_rooms.sh: $nm failed on $o:" >&2; cat "$tmp/nm.err" >&2; exit 2; }
  awk -v room="$room" '$2 == "U" { print "U", room, $1; next } NF >= 2 { print "D", room, $1 }' \
    "$tmp/nm.out" >>"$tmp/symbols"
done <"$tmp/objects"
[ "$count" -gt 0 ] || { echo "check_rooms.sh: no object file of $src found in $*" >&2; exit 2; }

# ---- the public API: the functions declared in include/*.h (comments removed) ----
for h in "$inc"/*.h; do
  awk '
    { line = $0; out = ""
      while (line != "") {
        if (incomment) {
          p = index(line, "*/"); if (p == 0) { line = "" } else { line = substr(line, p + 2); incomment = 0 }
        } else {
          p = index(line, "/*"); q = index(line, "//")
          if (q > 0 && (p == 0 || q < p)) { out = out substr(line, 1, q - 1); line = "" }
          else if (p == 0) { out = out line; line = "" }
          else { out = out substr(line, 1, p - 1) " "; line = substr(line, p + 2); incomment = 1 }
        }
      }
      print out }' "$h"
done | grep -oE '[A-Za-z_][A-Za-z0-9_]*[[:space:]]*\(' | sed 's/[[:space:]]*($//' | sort -u >"$tmp/api"

# ---- the graph, its circles, the stage rooms ----
awk -v quiet="$quiet" -v count="$count" -v rooms_file="$rooms" '
  FILENAME == rooms_file {
    sub(/\r$/, "")
    if ($0 ~ /^[[:space:]]*(#|$)/) next
    if ($1 == "stage") { stage[$2] = 1; nstage++; next }
    if ($1 == "known-circle") {
      nk++; set = ""; why = ""; n = 0
      for (i = 2; i <= NF; i++) {
        if ($i == "--") { for (j = i + 1; j <= NF; j++) why = why (why == "" ? "" : " ") $j; break }
        names[++n] = $i
      }
      known_set[nk] = sorted_set(names, n); known_why[nk] = why; known_seen[nk] = 0
      next
    }
    printf "check_rooms.sh: %s: line not understood: %s\n", rooms_file, $0; bad_rooms = 1
    next
  }
  FILENAME ~ /\/api$/ { api[$1] = 1; next }
  FILENAME ~ /\/stale$/ { stale[$1] = 1; next }
  $1 == "D" { if (!($3 in owner)) owner[$3] = $2; else if (owner[$3] != $2) dup[$3] = owner[$3] " " $2; room[$2] = 1; next }
  $1 == "U" { ref[++nref] = $2 SUBSEP $3; room[$2] = 1; next }
  END {
    if (bad_rooms) exit 2
    for (r in room) nroom++
    # edges a -> b with their symbols
    for (i = 1; i <= nref; i++) {
      split(ref[i], f, SUBSEP); a = f[1]; s = f[2]
      if (!(s in owner)) continue
      b = owner[s]
      if (a == b) continue
      if (!((a, b) in edge)) { edge[a, b] = s; nedge++; adj[a] = adj[a] " " b } else edge[a, b] = edge[a, b] ", " s
      if ((a in stage) && (s in api)) { bad_stage[++nbad] = a SUBSEP s SUBSEP b }
    }
    if (!quiet) {
      print "calls between the files of src/ (file -> file: symbols):"
      n = sort_keys(room, order)
      for (i = 1; i <= n; i++) {
        a = order[i]; m = split(adj[a], t, " "); sort_array(t, m)
        for (j = 1; j <= m; j++) printf "  %s -> %s: %s\n", a, t[j], edge[a, t[j]]
      }
    }
    for (s in dup) printf "note: %s is defined in more than one file: %s\n", s, dup[s]
    for (r in stage) if (!(r in room)) printf "note: stage room %s (in %s) has no object file\n", r, rooms_file
    for (r in stale) printf "note: stale object of %s (no such file in src/): ignored\n", r
    # strongly connected components (Tarjan): every component of more than one file is a circle
    idx = 0; sp = 0; ncomp = 0
    n = sort_keys(room, order)
    for (i = 1; i <= n; i++) if (!(order[i] in index_of)) tarjan(order[i])
    fail = 0
    for (c = 1; c <= ncomp; c++) {
      m = split(comp[c], members, " ")
      if (m < 2) continue
      key = sorted_set(members, m)
      cycle = find_cycle(members, m)
      known = 0
      for (k = 1; k <= nk; k++) {
        if (known_set[k] == key) known = k
        if (subset(known_set[k], members, m)) known_seen[k] = 1
      }
      if (known) nknown++
      if (known) printf "known circle (.ci/rooms.txt: %s): %s\n", known_why[known], cycle
      else { printf "CIRCLE between the files of src/: %s\n", cycle; fail = 1 }
      if (split(cycle, t, " -> ") - 1 < m) printf "  (one circle shown; these files all reach each other: %s)\n", key
      sort_array(members, m)
      for (i = 1; i <= m; i++) for (j = 1; j <= m; j++)
        if ((members[i], members[j]) in edge) printf "  %s -> %s: %s\n", members[i], members[j], edge[members[i], members[j]]
    }
    for (k = 1; k <= nk; k++) if (!known_seen[k]) {
      printf "STALE known circle in %s: %s are no longer in a circle (%s): delete the line\n", rooms_file, known_set[k], known_why[k]
      fail = 1
    }
    for (i = 1; i <= nbad; i++) {
      split(bad_stage[i], f, SUBSEP)
      printf "STAGE ROOM CALLS THE PUBLIC API: %s calls %s (declared in include/, defined in %s)\n", f[1], f[2], f[3]
      fail = 1
    }
    ncircles = 0; for (c = 1; c <= ncomp; c++) if (split(comp[c], t, " ") > 1) ncircles++
    printf "rooms: %d files of src/, %d calls between files, %d circle(s) (%d known), %d stage room(s), %d call(s) of the public API from a stage room: %s\n", count, nedge, ncircles, nknown, nstage, nbad, fail ? "FAILED" : "ok"
    exit fail
  }
  # 1 when every file of the set (names separated by spaces) is one of members[1..m]
  function subset(set, members, m,   names, n, i, j, found) {
    n = split(set, names, " ")
    for (i = 1; i <= n; i++) {
      found = 0
      for (j = 1; j <= m; j++) if (members[j] == names[i]) found = 1
      if (!found) return 0
    }
    return 1
  }
  function tarjan(v,   list, m, i, w) {
    index_of[v] = idx; low[v] = idx; idx++
    stack[++sp] = v; on_stack[v] = 1
    m = split(adj[v], list, " ")
    for (i = 1; i <= m; i++) {
      w = list[i]
      if (!(w in index_of)) { tarjan(w); if (low[w] < low[v]) low[v] = low[w] }
      else if (on_stack[w] && index_of[w] < low[v]) low[v] = index_of[w]
    }
    if (low[v] == index_of[v]) {
      ncomp++; comp[ncomp] = ""
      do { w = stack[sp--]; on_stack[w] = 0; comp[ncomp] = comp[ncomp] " " w } while (w != v)
    }
  }
  # one cycle through the first member (in name order): a breadth-first path back to it
  function find_cycle(members, m,   in_c, s, i, q, head, tail, v, list, k, w, prev, seen, path) {
    for (i = 1; i <= m; i++) in_c[members[i]] = 1
    sort_array(members, m); s = members[1]
    head = 1; tail = 0; q[++tail] = s; seen[s] = 1
    while (head <= tail) {
      v = q[head++]
      k = split(adj[v], list, " "); sort_array(list, k)
      for (i = 1; i <= k; i++) {
        w = list[i]
        if (!(w in in_c)) continue
        if (w == s) { path = s; while (v != s) { path = v " -> " path; v = prev[v] } return s " -> " path }
        if (!(w in seen)) { seen[w] = 1; prev[w] = v; q[++tail] = w }
      }
    }
    return s
  }
  function sorted_set(arr, n,   i, copy, out) {
    for (i = 1; i <= n; i++) copy[i] = arr[i]
    sort_array(copy, n); out = ""
    for (i = 1; i <= n; i++) out = out (i > 1 ? " " : "") copy[i]
    return out
  }
  function sort_keys(set, out,   k, n) { n = 0; for (k in set) out[++n] = k; sort_array(out, n); return n }
  function sort_array(a, n,   i, j, t) {
    for (i = 2; i <= n; i++) { t = a[i]; for (j = i - 1; j >= 1 && a[j] > t; j--) a[j + 1] = a[j]; a[j + 1] = t }
  }
' "$rooms" "$tmp/api" "$tmp/stale" "$tmp/symbols"
