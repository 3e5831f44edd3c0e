# tests/cli/tilde.sh - a path typed with ~ or ~/ means the home directory,
# wherever a path is typed: run -o and -f, analyze, export and its -d,
# script, open, shell FILE and the save command; ~user is that user's.
# HOME is the test's own directory (lib.sh), and the commands run from
# elsewhere, so a ~ taken as a directory name would be seen.
. "$(dirname "$0")/lib.sh"
mkdir -p "$T/cwd"
cd "$T/cwd" || exit 1
B=$BENCHTOP
printf 'release 10; wait 1; record one\n' >"$HOME/exp.txt"

"$B" run free -f '~/exp.txt' -o '~/lab.bts' >run.out 2>run.err
ok "run -f ~/FILE reads the script in HOME" grep -q 'reading 1 "one"' run.out
ok "run -o ~/FILE saves in HOME" [ -s "$HOME/lab.bts" ]
ok "  and makes no directory called ~" [ ! -e "$T/cwd/~" ]
"$B" analyze '~/lab.bts' >an.out 2>&1
ok "analyze ~/FILE" grep -q 'ANALYSIS' an.out
"$B" script '~/lab.bts' >sc.out 2>&1
ok "script ~/FILE" grep -q 'release 10$' sc.out
mkdir "$HOME/csv"
"$B" export '~/lab.bts' -d '~/csv' >ex.out 2>&1
ok "export ~/FILE -d ~/DIR" [ -s "$HOME/csv/readings.csv" ]
"$B" export '~/lab.bts' -d '~' >ex2.out 2>&1
ok "export -d ~ (the home itself)" [ -s "$HOME/readings.csv" ]
printf 'readings\nsave ~/again.bts\n' | "$B" shell '~/lab.bts' >sh.out 2>sh.err
ok "shell ~/FILE takes the session up" grep -q ' one ' sh.out
ok "the save command writes ~/FILE in HOME" grep -q '^log 0.000 release 10$' "$HOME/again.bts"
printf 'save ~/new.bts\n' | "$B" shell free >/dev/null 2>&1
ok "  on a new bench too" [ -s "$HOME/new.bts" ]
printf 'readings\n' | TERM=dumb "$B" open '~/lab.bts' >op.out 2>op.err
ok "open ~/FILE" grep -q ' one ' op.out
me=$(id -un 2>/dev/null)
if [ -n "$me" ] && home=$(getent passwd "$me" | cut -d: -f6) && [ -d "$home" ]; then
	# Reading only: nothing is written in a real home directory.
	"$B" analyze "~$me/no-such-benchtop-file.bts" >/dev/null 2>u.err
	ok "~USER is that user's home, from the password file" \
		grep -qF "$home/no-such-benchtop-file.bts" u.err
fi
"$B" analyze '~no-such-user-bt/lab.bts' >/dev/null 2>nu.err
ok "~USER with no such user is left as typed, and named" grep -qF '~no-such-user-bt/lab.bts' nu.err
finish
