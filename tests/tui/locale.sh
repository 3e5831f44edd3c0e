# tests/tui/locale.sh - the screen in a locale that writes a decimal comma
# (de_DE.UTF-8, built here with localedef): numbers are still typed, shown,
# logged and autosaved with a point, so `set M 0.5` is taken and the
# autosave opens everywhere else. The screen takes the locale for its
# characters only.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}
mkdir -p "$T/locale"
if ! localedef -i de_DE -f UTF-8 "$T/locale/de_DE.UTF-8" >/dev/null 2>&1; then
	fail "localedef could not build de_DE.UTF-8 (make deps installs the locales package)"
	finish
	exit
fi
# the locale works: its decimal point is a comma
ok "de_DE.UTF-8 in this test's locale has a decimal comma" \
	sh -c "[ \"\$(LOCPATH=$T/locale LC_ALL=de_DE.UTF-8 locale decimal_point)\" = , ]"

BT_ENV="$BT_ENV LOCPATH=$T/locale LC_ALL=de_DE.UTF-8"
bench free
check "the bench opens in de_DE.UTF-8" wait_for "controls"
tmx send-keys ':set M 0.5' Enter
check "set M 0.5 is taken, and shown with a point" wait_for "M = 0.5 kg"
tmx send-keys ':release 12.5' Enter
check "release 12.5 is taken" wait_for "released the bar end from +12.5 mm"
tmx send-keys q
check "q quits" exited 0
check "the autosave logs the values with points" \
	sh -c "grep -q 'set M 0.5\$' '$AUTOSAVE' && grep -q 'release 12.5\$' '$AUTOSAVE'"
check "and opens in the C locale" sh -c "LC_ALL=C '$BENCHTOP' script '$AUTOSAVE' >/dev/null"
finish
