# tests/expect/screen.tcl - what the lab scripts (tests/expect/*.exp)
# share. Each drives benchtop on a pseudo-terminal of 80x24 as a student
# at the bench would: it types a command, waits for the screen to say what
# happened, and goes on; at the end it opens the analysis and quits. It
# prints PASS:/FAIL: lines, which tests/run-tests.sh counts; run.sh beside
# it gives it a scratch directory and checks what it left there.
#
# Reading the screen: benchtop draws with curses, which sends only what
# changed, so text that is partly on the screen already can come as a few
# characters, with cursor moves in place of unchanged blanks. look lets
# escape sequences stand between the characters and cursor moves for
# blanks, and when the text has not come within a second it presses
# Ctrl-L, which makes benchtop draw the whole screen again: what it finds
# is what is on the screen, not what happened to be sent. Every wait is
# on text; none is for a time.

set bt $env(BENCHTOP)
set dir $env(LAB_DIR)
set failures 0
log_user 0
match_max 100000
set stty_init "rows 24 cols 80"
set env(TERM) xterm
set env(LANG) C.UTF-8
catch {unset env(LC_ALL)}

proc pass {what} { puts "PASS: $what" }
proc fail {what} {
	global failures
	puts "FAIL: $what"
	incr failures
}

# pattern TEXT: a regular expression for TEXT as curses sends it
proc pattern {text} {
	set esc {\x1b(?:\[[0-9;?]*[A-Za-z]|[()][0-9A-Za-z]|[=>])}
	set re ""
	set first 1
	foreach c [split $text ""] {
		if {!$first} { append re "(?:$esc)*" }
		set first 0
		if {$c eq " "} {
			append re "(?: |$esc)+"
		} elseif {[string is alnum $c]} {
			append re $c
		} else {
			append re "\\$c"
		}
	}
	return $re
}

# look TEXT [SECONDS]: 1 once TEXT is on the screen (within SECONDS, 30)
proc look {text {secs 30}} {
	set re [pattern $text]
	set timeout 1
	set end [expr {[clock milliseconds] + $secs * 1000}]
	while {[clock milliseconds] < $end} {
		expect {
			-re $re { return 1 }
			timeout { send "\014" }
			eof { return 0 }
		}
	}
	return 0
}

# shown: the end of what benchtop sent, as plain text, for a failure's
# report (everything it sent goes to LAB_DIR/stream.log)
proc shown {} {
	global dir
	log_file
	set f [open $dir/stream.log]
	set s [read $f]
	close $f
	regsub -all {\x1b(?:\[[0-9;?]*[A-Za-z]|[()][0-9A-Za-z]|[=>])} $s " " s
	regsub -all {[ \t\r\n]+} $s " " s
	return [string range $s end-400 end]
}

# step DESCRIPTION TEXT [SECONDS]: PASS once TEXT is on the screen; FAIL
# and the end of the lab otherwise (what follows would only fail too)
proc step {what text {secs 30}} {
	if {[look $text $secs]} {
		pass $what
		return
	}
	fail "$what (no \"$text\" on the screen within $secs s)"
	puts "    | [shown]"
	hang_up
	exit 1
}

# hang_up: the terminal goes (benchtop is hung up on, autosaves and
# ends), and then its status is collected. Closing comes first: while
# expect held the terminal and read nothing, benchtop would block
# writing to it and the wait would never end.
proc hang_up {} {
	catch close
	catch wait
}

# type LINE: a command typed on the bench's command line
proc type {line} { send -- ":$line\r" }

# bench LAB: benchtop's LAB bench, new, in a shell that keeps the
# terminal's modes before and after (run.sh compares them) and says how
# it ended
proc bench {lab} {
	global bt dir spawn_id
	log_file -a -noappend $dir/stream.log
	spawn sh -c "stty -a >$dir/stty-before.txt; '$bt' --new $lab; echo EXITED \$?; stty -a >$dir/stty-after.txt"
}

# quit_bench: q from the bench, and the checks that it leaves at once with
# status 0 and gives the screen back (curses leaves the alternate screen)
proc quit_bench {} {
	global failures
	send "q"
	set timeout 20
	expect {
		-re {\x1b\[\?1049l} { pass "q leaves the bench's screen for the shell's" }
		timeout { fail "q did not leave the bench's screen" }
		eof { fail "benchtop ended without leaving its screen" }
	}
	expect {
		-re {EXITED ([0-9]+)} {
			set rc $expect_out(1,string)
			if {$rc == 0} { pass "benchtop exits with status 0" } else { fail "benchtop exited $rc" }
		}
		timeout { fail "benchtop did not exit" }
		eof { fail "benchtop's shell ended without its status" }
	}
	set timeout 20
	expect eof
	hang_up
}

# analysis ITEM...: a opens the analysis pane; each ITEM is a text that
# must be on it, or PgDn, which pages on; q closes the pane again
proc analysis {args} {
	send "a"
	foreach item $args {
		if {$item eq "PgDn"} {
			send "\033\[6~"
		} else {
			step "the analysis shows \"$item\"" $item
		}
	}
	send "q"
	step "q closes the analysis" "controls"
}
