# tests/tui/writes.sh - an animating bench sends each frame to its terminal
# in one write (tui/screen.c): every write wakes whatever holds the other
# end, sshd for a class, so four to six a frame (what ncurses did by itself)
# cost a server of students as much as the frames did. Counted from the
# kernel's count of write calls (/proc/PID/io), while the drum writes.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

# syscw PID: the write calls PID has made so far
syscw() {
	awk '/^syscw:/ { print $2 }' "/proc/$1/io"
}

# writes_ok PID: over 2 s of a drum being written at 20 frames a second, at
# most 60 writes (1.5 a frame) and more than 5 (it was drawing). A machine
# too loaded to draw every frame writes fewer, never more.
writes_ok() {
	a=$(syscw "$1")
	sleep 2
	b=$(syscw "$1")
	n=$((b - a))
	[ "$n" -gt 5 ] && [ "$n" -le 60 ] && return 0
	echo "    $n writes in 2 s"
	return 1
}

bench --new free
check "the bench comes up" wait_for "controls (:set NAME VALUE)"
pid=$(bench_pid)
tmx send-keys ':release 20' Enter
check "the drum is written" wait_for "stylus writing"
check "a frame goes out in one write" writes_ok "$pid"
tmx send-keys q
check "q quits" exited 0
finish
