#!/bin/sh
# tests/cli/floors.sh - the folders are floors and includes run only down
# them (the DESIGN comments in engine/bench.h, labs/lab.h,
# saves/session_file.h, tui/tui.h and cli/cli.h): every quoted #include of
# every source file must resolve to a file in its own folder or one below.
. tests/cli/lib.sh

floors="engine labs saves tui cli" # ground first

floor_of() {
	n=0
	for f in $floors; do
		[ "$f" = "$1" ] && { echo $n; return; }
		n=$((n + 1))
	done
	echo -1
}

for dir in $floors; do
	mine=$(floor_of "$dir")
	bad=
	nfiles=0
	for src in "$dir"/*.c "$dir"/*.h; do
		[ -f "$src" ] || continue
		nfiles=$((nfiles + 1))
		# Each quoted include, resolved from the file's own folder.
		for inc in $(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$src"); do
			target=$(realpath -m --relative-to=. "$dir/$inc")
			if [ ! -f "$target" ]; then
				bad="$bad $src:$inc(missing)"
				continue
			fi
			theirs=$(floor_of "${target%%/*}")
			if [ "$theirs" -lt 0 ] || [ "$theirs" -gt "$mine" ]; then
				bad="$bad $src:$inc"
			fi
		done
	done
	if [ "$nfiles" -eq 0 ]; then
		fail "$dir/ holds no sources"
	elif [ -z "$bad" ]; then
		pass "$dir/: $nfiles files include only their own floor and those below"
	else
		fail "$dir/ includes upward:$bad"
	fi
done

# The terminal's libraries stay at the top: only tui/ draws (curses), and
# only the front ends read lines (readline: tui/ and the shell in cli/).
incl='^[[:space:]]*#[[:space:]]*include[[:space:]]*<'
for dir in engine labs saves tui cli; do
	pat='\(n\?curses\|ncursesw/\|readline/\)'
	what="curses or readline"
	case $dir in
	tui) continue ;;
	cli) pat='\(n\?curses\|ncursesw/\)' what=curses ;;
	esac
	hits=$(grep -l "$incl$pat" "$dir"/*.c "$dir"/*.h 2>/dev/null | tr '\n' ' ')
	ok "$dir/ does not include $what${hits:+ (but: $hits)}" [ -z "$hits" ]
done

# Each folder's main header says, under DESIGN, what it may include.
for h in engine/bench.h labs/lab.h saves/session_file.h tui/tui.h cli/cli.h; do
	ok "$h explains its floor under DESIGN" grep -q '^ \* DESIGN$' "$h"
done
finish
