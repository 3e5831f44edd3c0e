# tests/cli/install.sh - make install honours PREFIX and DESTDIR and puts the
# program, both man pages and the benches' references in place; make
# uninstall takes them away.
. "$(dirname "$0")/lib.sh"
root=$(pwd)
dest=$T/stage
make -s -C "$root" install PREFIX=/opt/bt DESTDIR="$dest" >"$T/install.log" 2>&1
ok "make install succeeds" [ $? -eq 0 ]
ok "the program is under DESTDIR/PREFIX/bin" [ -x "$dest/opt/bt/bin/benchtop" ]
ok "benchtop(1) is under share/man/man1" [ -f "$dest/opt/bt/share/man/man1/benchtop.1" ]
ok "benchtop-session(5) is under share/man/man5" [ -f "$dest/opt/bt/share/man/man5/benchtop-session.5" ]
ok "benchtop-class(7) is under share/man/man7" [ -f "$dest/opt/bt/share/man/man7/benchtop-class.7" ]
for f in "$root"/labs/*.md; do
	ok "the reference $(basename "$f") is under share/doc/benchtop" \
		cmp -s "$f" "$dest/opt/bt/share/doc/benchtop/$(basename "$f")"
done
ok "the installed program runs" sh -c "'$dest/opt/bt/bin/benchtop' list | grep -q '^free'"
make -s -C "$root" uninstall PREFIX=/opt/bt DESTDIR="$dest" >>"$T/install.log" 2>&1
ok "make uninstall removes the program" [ ! -e "$dest/opt/bt/bin/benchtop" ]
ok "and the man pages" [ ! -e "$dest/opt/bt/share/man/man7/benchtop-class.7" ]
ok "and the references" [ ! -e "$dest/opt/bt/share/doc/benchtop" ]
if command -v mandoc >/dev/null; then
	ok "the man pages lint clean" mandoc -Tlint -W warning "$root/man/benchtop.1" \
		"$root/man/benchtop-session.5" "$root/man/benchtop-class.7"
fi
finish
