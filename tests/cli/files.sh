# tests/cli/files.sh - saves that a rename would wreck are refused (a
# symbolic link, a FIFO, a device, a directory, a read-only file), reading
# a FIFO never blocks, a signal in the middle of a save leaves no
# temporary file in run and in the shell, and the exit status tells the
# truth when standard output cannot be written.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
cd "$T"

# leftovers: the names a save's temporary file would have (NAME.bts.*)
leftovers() { ls -a | grep '\.bts\.' ; }

$B run free -e 'hang 1; record' -o lab.bts >/dev/null
cp lab.bts keep.bts

# -o onto a symbolic link: refused, the link and its target as they were
ln -s keep.bts link.bts
$B run free -e 'hang 2; record' -o link.bts >/dev/null 2>link.err; rc=$?
ok "run -o onto a symbolic link fails (1)" [ $rc -eq 1 ]
ok "and says it is a link, to what, and what to do" \
	grep -q "cannot save link.bts: it is a symbolic link to keep.bts; save to the file it names" link.err
ok "the link is still a link" [ -L link.bts ]
ok "and the file it names is unchanged" cmp -s lab.bts keep.bts

# save onto a FIFO, from the shell: refused at once, the FIFO left alone
mkfifo pipe.bts
printf 'hang 2; record\nsave pipe.bts\n' | $B shell free >/dev/null 2>fifo.err; rc=$?
ok "save onto a FIFO fails and the shell says so" \
	eval '[ $rc -eq 1 ] && grep -q "pipe.bts: it is a FIFO" fifo.err'
ok "the FIFO is still a FIFO" [ -p pipe.bts ]
mkdir adir.bts
$B run free -e 'hang 2' -o adir.bts >/dev/null 2>dir.err
ok "-o onto a directory says it is a directory" grep -q "adir.bts: it is a directory" dir.err
cp lab.bts ro.bts
chmod 444 ro.bts
$B run free -e 'hang 2; record' -o ro.bts >/dev/null 2>ro.err; rc=$?
ok "-o onto a read-only file is refused, even for root" \
	eval '[ $rc -eq 1 ] && grep -q "ro.bts: it is read-only" ro.err && cmp -s ro.bts lab.bts'
ok "no refused save left a temporary file" sh -c '[ -z "$(ls -a | grep "\.bts\.")" ]'

# reading: a FIFO nobody writes to is refused at once, not waited on.
# timeout only guards the old behaviour (blocking for good) from hanging
# the test run.
timeout 20 $B analyze pipe.bts 2>an.err; rc=$?
ok "analyze of a FIFO fails at once (1), naming it" \
	eval '[ $rc -eq 1 ] && grep -q "cannot open pipe.bts: it is a FIFO" an.err'
timeout 20 $B script pipe.bts >/dev/null 2>sc.err; rc=$?
ok "script of a FIFO too" [ $rc -eq 1 ]
mkfifo cmds.txt
timeout 20 $B run free -f cmds.txt 2>cmds.err; rc=$?
ok "run -f FIFO fails at once and points to -f -" \
	eval '[ $rc -eq 1 ] && grep -q "cmds.txt: it is a FIFO.*use -f - to read a pipe" cmds.err'
timeout 20 $B analyze /dev/zero 2>zero.err; rc=$?
ok "analyze /dev/zero is refused as a device, not read" \
	eval '[ $rc -eq 1 ] && grep -q "/dev/zero: it is a device" zero.err'
echo 'get K' | $B run free -f - >stdin.out
ok "run -f - still reads a pipe" grep -q "K = 2000" stdin.out

# A signal in the middle of a save. A session of about 22 MB takes a while
# to write and sync; SIGTERM goes as soon as the temporary file shows
# (polled), and the save must finish first, with nothing left behind.
i=0
while [ $i -lt 150 ]; do
	echo 'release 15; wait 6; record'
	i=$((i + 1))
done >big.txt
# kill_mid_save NAME COMMAND...: runs COMMAND in the background, sends
# SIGTERM once NAME.bts.* exists, and leaves its status in $st and whether
# the temporary file was seen in $seen. A save that slipped between two
# looks (a fast disk, tmpfs) is tried again, up to five times.
kill_mid_save() {
	name=$1
	shift
	tries=0
	seen=0
	while [ $seen -eq 0 ] && [ $tries -lt 5 ]; do
		rm -f "$name.bts"
		"$@" >/dev/null 2>&1 &
		pid=$!
		n=0
		while [ $n -lt 3000 ] && kill -0 $pid 2>/dev/null; do
			if ls -a | grep -q "^$name\.bts\."; then
				seen=1
				break
			fi
			sleep 0.01
			n=$((n + 1))
		done
		kill -TERM $pid 2>/dev/null
		wait $pid
		st=$?
		tries=$((tries + 1))
	done
}
kill_mid_save big $B run free -f big.txt -o big.bts
ok "run: SIGTERM came while the temporary file was there" [ $seen -eq 1 ]
ok "run: SIGTERM ends it (143)" [ $st -eq 143 ]
ok "run: no temporary file is left" sh -c '[ -z "$(ls -a | grep "^big\.bts\.")" ]'
ok "run: the save was finished first" sh -c "$B analyze big.bts >/dev/null"

printf 'save shellbig.bts\n' >>big.txt
kill_mid_save shellbig sh -c "exec $B shell free <big.txt"
ok "shell: SIGTERM came while the temporary file was there" [ $seen -eq 1 ]
ok "shell: SIGTERM ends it (143)" [ $st -eq 143 ]
ok "shell: no temporary file is left" sh -c '[ -z "$(ls -a | grep "^shellbig\.bts\.")" ]'
ok "shell: the save was finished first" sh -c "$B analyze shellbig.bts >/dev/null"

# A file-size limit during a save: a clean failure with a message, not a
# death by SIGXFSZ with half a file left.
(ulimit -f 64 && exec $B run free -f big.txt -o limit.bts) >/dev/null 2>limit.err; rc=$?
ok "run past the file-size limit exits 1, not by SIGXFSZ" [ $rc -eq 1 ]
ok "and says the file is too large" grep -q "cannot save limit.bts: File too large" limit.err
ok "and leaves no temporary file" sh -c '[ -z "$(ls -a | grep "^limit\.bts\.")" ]'

# Exit status: output that could not be written is a failure
if [ -w /dev/full ]; then
	$B analyze lab.bts >/dev/full 2>full.err; rc=$?
	ok "analyze >/dev/full exits 1" [ $rc -eq 1 ]
	ok "and says why on standard error" grep -q "cannot write standard output: No space left" full.err
	$B analyze lab.bts --json >/dev/full 2>/dev/null
	ok "analyze --json >/dev/full exits 1" [ $? -eq 1 ]
	$B run free -e 'hang 1; record' >/dev/full 2>/dev/null
	ok "run >/dev/full exits 1" [ $? -eq 1 ]
	echo 'get K' | $B shell free >/dev/full 2>/dev/null
	ok "shell >/dev/full exits 1" [ $? -eq 1 ]
	$B script lab.bts >/dev/full 2>/dev/null
	ok "script >/dev/full exits 1" [ $? -eq 1 ]
	$B list >/dev/full 2>/dev/null
	ok "list >/dev/full exits 1" [ $? -eq 1 ]
	$B --help >/dev/full 2>/dev/null
	ok "--help >/dev/full exits 1" [ $? -eq 1 ]
else
	fail "/dev/full is not there to write to"
fi
$B analyze lab.bts >&- 2>closed.err; rc=$?
ok "analyze with standard output closed exits 1 and says so" \
	eval '[ $rc -eq 1 ] && grep -q "cannot write standard output" closed.err'
$B analyze nosuch.bts >/dev/full 2>/dev/null
ok "a failure before any output keeps its own status" [ $? -eq 1 ]
$B analyze lab.bts >ok.out; rc=$?
ok "analyze to a file still exits 0" eval '[ $rc -eq 0 ] && [ -s ok.out ]'
finish
