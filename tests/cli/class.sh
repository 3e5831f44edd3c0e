#!/bin/sh
# tests/cli/class.sh - a class with real Unix accounts: the instructor (the
# user running the test, root in CI) makes it with --group, two students
# in that group each get a rig of their own and submit, and neither can
# list, read, replace or remove the other's submission, through benchtop or
# the shell; someone outside the group cannot join at all. Also: joining
# by BENCHTOP_CLASS and by /etc/benchtop/class (in a mount namespace of its
# own, so the machine's file is never touched), and submit's refusals.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
cd "$T" || exit 1

script='hang 1; record; hang 2; record; hang 3; record; hang 4; record; hang 0; answer K 2000'

# --- one user: what needs no second account
"$B" class init "$T/solo" --name "Solo class" >init.out 2>&1
ok "class init makes a class and says how students join" \
	grep -q "students join with: benchtop --class $T/solo" init.out
"$B" class init "$T/solo" --due "2020-01-01" >/dev/null 2>&1
BENCHTOP_CLASS="$T/solo" "$B" run free -e "$script" -o env.bts >/dev/null 2>&1
ok "BENCHTOP_CLASS joins the class: the session records it" grep -qx 'class "Solo class"' env.bts
ok "  the login from the password file" grep -qx "login $(id -un)" env.bts
ok "  and the rig number" grep -Eqx 'rig [0-9a-f]{32}' env.bts
"$B" --class "$T/solo" submit env.bts >sub.out 2>&1
ok "benchtop submit FILE gives a receipt with the file's SHA-256" grep -q '^  sha256: [0-9a-f]\{64\}$' sub.out
name=$(sed -n 's/^  file: //p' sub.out)
ok "  and the file in the drop box is the one the receipt names" \
	[ "$(sha256sum "$T/solo/submit/$name" | cut -d' ' -f1)" = "$(sed -n 's/^  sha256: //p' sub.out)" ]
ok "  past the due date it says late" grep -q 'late: after the class' sub.out
"$B" run free -e "$script" -o plain.bts >/dev/null 2>&1
"$B" --class "$T/solo" submit plain.bts >plain.out 2>&1
rc=$?
ok "a session made outside a class is refused by submit, status 1 ($(cat plain.out))" \
	[ $rc -eq 1 ] && grep -q 'not made in a class' plain.out
"$B" run free -e "hang 1; record; submit" >nosub.out 2>&1
ok "submit outside a class says so" grep -q 'not in a class' nosub.out
"$B" --class "$T/nowhere" run free -e "record" >nc.out 2>&1
rc=$?
ok "a --class that is not a class stops with a clear message ($(cat nc.out))" \
	[ $rc -eq 1 ] && grep -q "is not a class" nc.out
"$B" class init "$T/closed" --hide-analysis >/dev/null 2>&1
"$B" --class "$T/closed" run free -e "hang 1; record; analyze" >closed.out 2>&1
rc=$?
ok "with --hide-analysis, analyze is refused until the student submits" \
	[ $rc -eq 1 ] && grep -q 'the analysis opens once you have submitted' closed.out
"$B" --class "$T/closed" run free -e "hang 1; record; hang 2; record; submit; analyze" >open.out 2>&1
ok "  and opens once submitted" grep -q '^Spring test: K = ' open.out
"$B" --class "$T/solo" run free -e "hang 1; record; hang 2; record; analyze" >solo.out 2>&1
ok "  while a class without it leaves the analysis open" grep -q '^Spring test: K = ' solo.out
mkdir "$T/busy" && touch "$T/busy/x"
"$B" class init "$T/busy" >busy.out 2>&1
ok "class init refuses a directory that holds files and is not a class" \
	grep -q 'holds files and is not a class' busy.out

# /etc/benchtop/class names the default class: in a mount namespace of its
# own, where a bind mount puts a file of the test's there.
if [ "$(id -u)" = 0 ] && unshare -m true 2>/dev/null; then
	mkdir -p "$T/etc" && echo "$T/solo" >"$T/etc/class"
	unshare -m sh -c "mkdir -p /etc/benchtop 2>/dev/null; mount --bind '$T/etc' /etc/benchtop &&
		'$B' run free -e 'record' -o '$T/sys.bts'" >/dev/null 2>&1
	ok "/etc/benchtop/class names the class every benchtop joins by default" \
		grep -qx 'class "Solo class"' "$T/sys.bts"
	rmdir /etc/benchtop 2>/dev/null # only if the test made it, and empty
else
	echo "(skipped: /etc/benchtop/class needs root and a mount namespace)"
fi

# --- two students, real accounts
if [ "$(id -u)" != 0 ] || ! command -v useradd >/dev/null || ! command -v runuser >/dev/null; then
	echo "(skipped: two students need root to make their accounts)"
	exit $((failures > 0))
fi
g=btc$$ s1=bts1$$ s2=bts2$$ s3=bts3$$
cleanup() {
	for u in $s1 $s2 $s3; do userdel "$u" >/dev/null 2>&1; done
	groupdel "$g" >/dev/null 2>&1
	rm -rf "$T"
}
trap cleanup EXIT
groupadd "$g" && useradd -M -N -g "$g" -d "$T/h1" "$s1" && useradd -M -N -g "$g" -d "$T/h2" "$s2" &&
	useradd -M -N -d "$T/h3" "$s3" || { fail "could not make the test's accounts"; exit 1; }
mkdir -p "$T/h1" "$T/h2" "$T/h3"
chown "$s1" "$T/h1"; chown "$s2" "$T/h2"; chown "$s3" "$T/h3"
chmod 711 "$T"
# the program must be reachable by the students
dir=$(dirname "$B")
while [ "$dir" != / ]; do chmod o+x "$dir" 2>/dev/null; dir=$(dirname "$dir"); done
as() { u=$1 h=$2; shift 2; runuser -u "$u" -- env HOME="$h" XDG_DATA_HOME="$h" "$@"; }

"$B" class init "$T/cls" --group "$g" --name "Lab A" >cls.out 2>&1
ok "class init --group gives the class the students' group" [ "$(stat -c %G "$T/cls")" = "$g" ]
ok "  and the drop box and the live area the instructor's own" \
	[ "$(stat -c %G "$T/cls/submit")" = "$(id -gn)" ] && [ "$(stat -c %G "$T/cls/live")" = "$(id -gn)" ]
ok "  with the modes set: the class 2750, the drop box and the live area 3733" \
	[ "$(stat -c %a "$T/cls")" = 2750 ] && [ "$(stat -c %a "$T/cls/submit")" = 3733 ] &&
	[ "$(stat -c %a "$T/cls/live")" = 3733 ]
for u in 1 2; do
	eval "user=\$s$u"
	(cd "$T/h$u" && as "$user" "$T/h$u" "$B" --class "$T/cls" run free -e "$script" -o "$T/h$u/mine.bts") \
		>"run$u.out" 2>&1
	as "$user" "$T/h$u" "$B" --class "$T/cls" submit "$T/h$u/mine.bts" >"sub$u.out" 2>&1
done
ok "student 1's session is on a rig of student 1's" grep -qx "login $s1" "$T/h1/mine.bts"
ok "student 2's on student 2's" grep -qx "login $s2" "$T/h2/mine.bts"
ok "  and the two rigs differ" [ "$(grep '^rig ' "$T/h1/mine.bts")" != "$(grep '^rig ' "$T/h2/mine.bts")" ]
ok "  and so do their spring tests' readings (the same commands)" \
	sh -c "! cmp -s '$T/h1/mine.bts' '$T/h2/mine.bts' && [ \"\$(grep '^num ext_mm' '$T/h1/mine.bts')\" != \"\$(grep '^num ext_mm' '$T/h2/mine.bts')\" ]"
(cd "$T/h1" && as "$s1" "$T/h1" "$B" --class "$T/cls" run free -e "$script" -o "$T/h1/again.bts") >/dev/null 2>&1
ok "student 1 gets the same rig again: the same session, byte for byte" cmp -s "$T/h1/mine.bts" "$T/h1/again.bts"
f1=$(sed -n 's/^  file: //p' sub1.out)
f2=$(sed -n 's/^  file: //p' sub2.out)
ok "both submissions land in the drop box" [ -n "$f1" ] && [ -f "$T/cls/submit/$f1" ] && [ -f "$T/cls/submit/$f2" ]
ok "  owned by their students, readable by the instructor's group (0640)" \
	[ "$(stat -c '%U %G %a' "$T/cls/submit/$f1")" = "$s1 $(id -gn) 640" ]
# the students' status files in the live area: each can write its own,
# no neighbour can list or read them
lf=$(ls "$T/cls/live/$s1".*.live 2>/dev/null | head -n 1)
ok "student 1's benchtop wrote its status to the live area ($(basename "$lf"))" [ -n "$lf" ]
as "$s2" "$T/h2" cat "$lf" >lcat.out 2>&1
as "$s2" "$T/h2" ls "$T/cls/live" >lls.out 2>&1
ok "  which student 2 can neither read nor list" \
	sh -c "! grep -q benchtop-live lcat.out && ! grep -q '$s1' lls.out"
as "$s2" "$T/h2" ls "$T/cls/submit" >ls.out 2>&1
ok "student 2 cannot list the drop box" sh -c "! grep -q '$s1' ls.out"
as "$s2" "$T/h2" cat "$T/cls/submit/$f1" >cat.out 2>&1
ok "nor read student 1's file, knowing its name" sh -c "! grep -q benchtop-session cat.out"
as "$s2" "$T/h2" "$B" analyze "$T/cls/submit/$f1" >an.out 2>&1
rc=$?
ok "nor through benchtop (status $rc: $(head -1 an.out))" [ $rc -ne 0 ] && grep -q 'Permission denied' an.out
as "$s2" "$T/h2" sh -c "echo x > '$T/cls/submit/$f1'" 2>/dev/null
as "$s2" "$T/h2" rm -f "$T/cls/submit/$f1" 2>/dev/null
as "$s2" "$T/h2" mv "$T/cls/submit/$f2" "$T/cls/submit/$f1" 2>/dev/null
ok "nor replace, remove or rename over it (sticky drop box)" \
	[ "$(sha256sum <"$T/cls/submit/$f1" | cut -d' ' -f1)" = "$(sed -n 's/^  sha256: //p' sub1.out)" ]
as "$s2" "$T/h2" "$B" --class "$T/cls" submit "$T/h1/mine.bts" >steal.out 2>&1
ok "student 2 cannot submit student 1's session as theirs" grep -q "not on $s2's" steal.out
as "$s3" "$T/h3" "$B" --class "$T/cls" run free -e record >out3.out 2>&1
rc=$?
ok "a user outside the class's group cannot join it ($(cat out3.out))" \
	[ $rc -eq 1 ] && grep -q 'Permission denied' out3.out
# The class keeps the analysis from its students until they submit: a
# student's own file too, through benchtop analyze; not the instructor's.
"$B" class init "$T/cls" --group "$g" --hide-analysis >/dev/null 2>&1
as "$s1" "$T/h1" "$B" --class "$T/cls" analyze "$T/h1/mine.bts" >kept.out 2>&1
rc=$?
ok "with --hide-analysis a student's benchtop analyze FILE is refused (status $rc)" \
	[ $rc -eq 1 ] && grep -q 'keeps the analysis until you have submitted' kept.out
"$B" --class "$T/cls" analyze "$T/h1/mine.bts" >inst.out 2>&1
ok "  and the instructor's is not" grep -q '^Spring test: K = ' inst.out
finish
