# tests/cli/options.sh - a bad option or argument on benchtop's command
# line says what was wrong, naming it, before the usage, and exits 2.
. "$(dirname "$0")/lib.sh"
cd "$T" || exit 1
B=$BENCHTOP
"$B" run free -e 'record' -o lab.bts >/dev/null

said() { [ "$(head -n 1 err.txt)" = "benchtop: $1" ]; }
# refused WHY ARGS...: benchtop ARGS exits 2, its first line of standard
# error is "benchtop: WHY" word for word, and the usage follows it.
refused() {
	why=$1
	shift
	"$B" "$@" </dev/null >out.txt 2>err.txt
	rc=$?
	ok "benchtop $*: exits 2" [ "$rc" -eq 2 ]
	ok "  and says: $why" said "$why"
	ok "  then the usage" sed -n 2p err.txt | grep -q '^usage: benchtop'
}
refused "unknown option --foo" --foo
refused "unknown option --foo" --foo free
refused "--seed needs a whole number from 0 to 9223372036854775807, got 'x'" --seed x free
refused "--seed needs a whole number from 0 to 9223372036854775807" free --seed
refused "--fps needs a number from 1 to 60, got '99'" --fps 99 free
refused "--fps needs a number from 1 to 60" --fps
refused "one bench at a time, got 'free' and 'gear'" free gear
refused "list takes nothing more, got 'x'" list x
refused "commands takes at most one bench, got 'free' and 'gear'" commands free gear
refused "no bench called 'nosuch' (benchtop list shows them)" commands nosuch
refused "open needs a session FILE" open
refused "open takes one FILE, got 'a' and 'b'" open a b
refused "unknown option --foo" shell --foo
refused "--seed needs a whole number from 0 to 9223372036854775807, got '-3'" shell free --seed -3
refused "shell takes one bench or one file, not 'free' and 'gear'" shell free gear
refused "run needs a bench (benchtop list shows them)" run
refused "run: unknown option --bogus" run free --bogus
refused "run: -o needs a FILE to save to" run free -o
refused "run: -f needs a SCRIPT file" run free -f
refused "run: --seed needs a whole number from 0 to 9223372036854775807, got 'x'" run free --seed x
refused "analyze needs a session FILE" analyze
refused "analyze takes one FILE, got 'lab.bts' and 'b.bts'" analyze lab.bts b.bts
refused "analyze: unknown option --yaml" analyze lab.bts --yaml
refused "export needs a session FILE" export
refused "export: -d needs the DIR to write to" export lab.bts -d
refused "export: unknown option --zip" export lab.bts --zip
refused "script needs a session FILE" script
refused "script takes one FILE, got 'lab.bts' and 'b.bts'" script lab.bts b.bts
finish
