# tests/tui/kiosk.sh - benchtop --kiosk, a shared lab account behind sshd's
# ForceCommand: the name comes first and a bad one (an escape, too long,
# empty, '../x') is refused; no path can be typed (save /tmp/x, ../x, ~/x
# are refused and make nothing; save mine lands in the name's own
# directory, the autosave too); '!sh' is no way out, Ctrl-Z does not
# suspend, a huge paste is refused and the screen answers after it; q ends
# benchtop with the terminal as it was; no subcommand or line mode; and a
# class with kiosk 1 forces it, takes only the roster's names and lets
# submit put the session in the drop box under the name given.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	# The same ~/.inputrc outside the kiosk does bind Ctrl-T (so the check
# above is one that can fail).
bench --new free
wait_for "controls (:set NAME VALUE)" >/dev/null
tmx send-keys : C-t Enter
check "outside the kiosk the macro is read" wait_for "hanger 0.70 kg"
finish
	exit
}
PROMPT="Your name or number:"
KDIR=$XDG_DATA_HOME/benchtop/kiosk
TMPX_BEFORE=$( [ -e /tmp/x ] && echo yes)
# name_is TEXT: the prompt's field holds exactly TEXT ("" for empty).
name_is() { screen | grep -q "^ *$PROMPT *$1 *\$"; }

# refused_with STATUS TEXT OUT RC: RC is STATUS and OUT says TEXT.
refused_with() { [ "$4" -eq "$1" ] && printf '%s\n' "$3" | grep -qF -- "$2"; }

# --- the line-mode ways in are refused before anything starts
for sub in shell "run free -e hang" "analyze x.bts" "export x.bts" "script x.bts" \
	"open x.bts" "submit x.bts" "free --seed 3" list; do
	out=$(env TERM=screen "$BENCHTOP" --kiosk $sub 2>&1 </dev/null)
	rc=$?
	ok "--kiosk $sub is refused (status 2) with a message: $(echo "$out" | head -n 1)" \
		refused_with 2 "is not taken with --kiosk" "$out" $rc
done
out=$("$BENCHTOP" --kiosk free 2>&1 </dev/null)
rc=$?
ok "without a terminal the kiosk ends (status 1), no line mode: $out" \
	refused_with 1 "the kiosk needs a terminal" "$out" $rc
ok "and says nothing of a line mode" sh -c "! printf '%s' \"\$1\" | grep -q 'line mode'" - "$out"

# --- the name prompt; the account's ~/.inputrc binds Ctrl-T to a macro,
# which the kiosk's command line must not read
printf '"\\C-t": "hang 0.7"\n' >"$HOME/.inputrc"
# With job control (set -m) benchtop has a process group of its own under
# the shell, as under a login shell, so that a Ctrl-Z would stop it (a
# group with no parent outside it is never stopped by the terminal).
rm -f "$T/status" "$T/sh.pid"
start "sh -c 'set -m; echo \$\$ >$T/sh.pid; stty -a >$T/stty-before.txt; env $BT_ENV $BENCHTOP --kiosk free; echo \$? >$T/status.new; mv $T/status.new $T/status; stty -a >$T/stty.txt; echo EXITED; sleep 30'"
check "the name is asked first" wait_for "$PROMPT"
check "and no bench is shown before it" sh -c "! tmux -L $SOCK capture-pane -p | grep -qF 'controls (:set'"
tmx send-keys Enter
check "an empty name is refused" wait_for "type your name or number first"
tmx send-keys -l ab
wait_for "$PROMPT ab" >/dev/null
tmx send-keys Escape
check "Esc is refused with a message" wait_for "Esc, control keys and letters past ASCII are not taken"
check "and the field is emptied" within 3 name_is ""
tmx send-keys -l "$(printf 'x\033[31mred')"
check "an escape sequence pasted is refused" wait_for "Esc, control keys"
check "and none of its tail is taken for a name" within 3 name_is ""
check "nor shown raw: the screen has no ESC in it" sh -c "! tmux -L $SOCK capture-pane -p | grep -q '$(printf '\033')'"
tmx send-keys -l "$(printf '%040d' 0)"
check "a name past 32 characters is refused" wait_for "a name is at most 32 characters"
check "and not taken cut short" within 3 name_is ""
head -c 20000 /dev/zero | tr '\0' 'n' >"$T/huge.txt"
tmx load-buffer "$T/huge.txt"
tmx paste-buffer
check "a huge paste is refused as too long" wait_for "a name is at most 32 characters"
tmx send-keys -l ../x
check "'../x' shows as typed, plain" within 3 name_is '\.\./x'
tmx send-keys Enter
check "and is refused as a name" wait_for "'../x' is not a name: letters, digits"
tmx send-keys C-u
tmx send-keys -l alice
tmx send-keys Enter
check "a good name opens the bench" wait_for "controls (:set NAME VALUE)"
check "the per-name directory is made" [ -d "$KDIR/alice" ]

# --- no path can be typed
k=0
for p in /tmp/x "$T/x" ../x "~/x" .hidden; do
	k=$((k + 1))
	tmx send-keys ":save $p" Enter
	check "save $p is refused with a clear message" \
		wait_for "in the kiosk, save takes a bare name such as mine, not a path"
	# a message of another kind in between, so that each refusal is seen
	tmx send-keys ":hang $k" Enter
	check "(and the next command's answer replaces it)" wait_for "hanger $k.00 kg"
done
check "and nothing was made: not $T/x, ../x, ~/x" \
	sh -c "[ ! -e '$T/x' ] && [ ! -e '$T/x.bts' ] && [ ! -e '$KDIR/x' ] && [ ! -e '$KDIR/x.bts' ] &&
		[ ! -e '$HOME/x' ] && [ ! -e '$HOME/x.bts' ] && [ ! -e '$KDIR/alice/.hidden.bts' ] &&
		[ ! -e '$KDIR/alice/x.bts' ]"
check "nor /tmp/x (unless it was there before)" sh -c "[ -n '$TMPX_BEFORE' ] || [ ! -e /tmp/x ]"
tmx send-keys ':hang 1' Enter
check "a command runs" wait_for "hanger 1.00 kg"
tmx send-keys ':record' Enter
check "a reading is taken before the save" wait_for 'reading 1 "hang 1 kg"'
tmx send-keys ':save mine' Enter
check "save mine is taken" wait_for "saved mine"
check "and lands in the name's own directory" wait_file "$KDIR/alice/mine.bts"
check "holding the session" grep -q '^log .* hang 1$' "$KDIR/alice/mine.bts"

# --- no way out
tmx send-keys : C-t Enter
tmx send-keys ':get L' Enter
wait_for "L = " >/dev/null
tmx send-keys ':!sh' Enter
check "!sh is no command" wait_for "unknown command '!sh'"
tmx send-keys ':shell' Enter
check "nor shell" wait_for "unknown command 'shell'"
p=$(bench_pid)
tmx send-keys C-z
tmx send-keys ':hang 2' Enter
check "after Ctrl-Z the screen still answers" wait_for "hanger 2.00 kg"
check "and benchtop was never stopped" sh -c "ps -o stat= -p $p | grep -qv T && [ ! -e '$T/status' ]"
head -c 5000 /dev/zero | tr '\0' 'a' >"$T/huge.txt"
tmx send-keys :
tmx load-buffer "$T/huge.txt"
tmx paste-buffer
tmx send-keys Enter
check "a huge paste on the command line is refused" wait_for "a command is at most 4096 bytes" 15
tmx send-keys ':hang 3' Enter
check "and the screen answers after it" wait_for "hanger 3.00 kg"
quit_gives_terminal_back
check "the autosave is the name's own" [ -s "$KDIR/alice/autosave-free.bts" ]
check "not the account's" [ ! -e "$XDG_DATA_HOME/benchtop/autosave-free.bts" ]
check "the autosave holds the session" grep -q '^log .* hang 3$' "$KDIR/alice/autosave-free.bts"
check "and the command line read no ~/.inputrc: Ctrl-T typed no macro" \
	sh -c "! grep -q 'hang 0.7' '$KDIR/alice/autosave-free.bts'"

# --- a saved session is opened again from the chooser, by its name only;
# a damaged one is listed with why and opens nothing; the autosaves are
# not listed; another name does not see them
printf 'not a session\n' >"$KDIR/alice/broken.bts"
bench_stty --kiosk
wait_for "$PROMPT" >/dev/null
tmx send-keys -l alice
tmx send-keys Enter
check "the chooser lists alice's saved session, its bench and when" \
	on_screen "mine +free +saved [0-9-]+ [0-9:]+"
check "the damaged one with why" on_screen "broken +cannot be opened: broken.bts:"
check "but not the autosave" sh -c "! tmux -L $SOCK capture-pane -p | grep -q autosave"
tmx send-keys -l broken
tmx send-keys Enter
check "choosing the damaged one says why and stays" \
	wait_for "broken cannot be opened: broken.bts:"
tmx send-keys Escape
tmx send-keys -l mine
tmx send-keys Enter
check "choosing mine resumes it on its bench" wait_for "resumed mine.bts"
tmx send-keys ':readings' Enter
check "with its reading" on_screen "^ +1  t=[0-9.]+ s  hang 1 kg +tip_mm="
check "and its state (hang 1)" on_screen "load 1.00 kg"
quit_gives_terminal_back
bench_stty --kiosk
wait_for "$PROMPT" >/dev/null
tmx send-keys -l dave
tmx send-keys Enter
check "another name gets the chooser" wait_for "choose a bench"
check "without alice's sessions" sh -c "! tmux -L $SOCK capture-pane -p | grep -qE 'mine|broken|saved sessions'"
tmx send-keys q
check "and q leaves" wait_for "EXITED"

# --- a class that asks for the kiosk, with a roster
printf 'bob   Bob Smith\ncarol\n' >"$T/roster"
"$BENCHTOP" class init "$T/cls" --kiosk --roster "$T/roster" >/dev/null 2>&1
ok "a kiosk class is made" grep -qx 'kiosk 1' "$T/cls/class.conf"
bench_stty --class "$T/cls" free
check "the class forces the kiosk: the name first" wait_for "$PROMPT"
check "with the class's name" wait_for "the class cls"
tmx send-keys -l eve
tmx send-keys Enter
check "a name not on the roster is refused" wait_for "'eve' is not on the class's roster"
tmx send-keys C-u
tmx send-keys -l bob
tmx send-keys Enter
check "one on it opens the bench" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':hang 1; record' Enter
check "a reading is taken" wait_for 'reading 1 "hang 1 kg"'
tmx send-keys ':submit' Enter
check "submit works from the kiosk" wait_for "submitted bob's free session to class cls"
check "the drop box holds it under the name given" \
	sh -c "ls '$T/cls/submit' | grep -q '^bob--free--'"
f=$(ls "$T/cls/submit"/bob--free--* 2>/dev/null | head -n 1)
check "with bob as its login" grep -Eqx 'login "?bob"?' "$f"
# The receipt may be too long for the message rows and open the history:
# Esc closes that, and says nothing is queued when there is none.
tmx send-keys Escape
check "the bench is shown again" on_screen "^ *: command .* q quit"
quit_gives_terminal_back
out=$("$BENCHTOP" --class "$T/cls" shell free 2>&1 </dev/null)
rc=$?
ok "the kiosk class refuses line mode too: $(echo "$out" | head -n 1)" \
	refused_with 2 "is not taken with --kiosk" "$out" $rc
ok "its instructor's commands still work (class init again)" \
	env BENCHTOP_CLASS="$T/cls" "$BENCHTOP" class init "$T/cls" --kiosk >/dev/null
# The same ~/.inputrc outside the kiosk does bind Ctrl-T (so the check
# above is one that can fail).
bench --new free
wait_for "controls (:set NAME VALUE)" >/dev/null
tmx send-keys : C-t Enter
check "outside the kiosk the macro is read" wait_for "hanger 0.70 kg"
finish
