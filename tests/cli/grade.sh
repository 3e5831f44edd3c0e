# tests/cli/grade.sh - benchtop grade DIR end to end: sessions made with
# benchtop --class DIR run and handed in with benchtop submit, graded; the
# JSON's keys as issue 13 names them, the CSV's rows, the table; a file
# edited by hand (end-of-session alone on its line) is altered; a file of
# another class or not a session is reported and the rest still grades;
# as root, a second real account submits too and gets a row of its own.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
cd "$T"
me=$(id -un)

$B class init cls --name lab13 --benches free >/dev/null 2>&1
$B class init other --benches free >/dev/null 2>&1
echo "$me free K 1.05" >cls/pins
# the spring test on a rig whose K is pinned at 2000 * 1.05 = 2100 N/m
$B --class cls run free -e "hang 1; record; hang 3; record; answer K 2150" -o good.bts >/dev/null
$B --class cls submit good.bts >/dev/null
ok "an honest session submitted" [ "$(ls cls/submit | wc -l)" -eq 1 ]
$B --class other run free -e "hang 1; record; answer K 1" -o other.bts >/dev/null
cp other.bts "cls/submit/$me--free--20260101T000000Z--0000000000000001.bts"
echo "not a session" >"cls/submit/$me--free--20260101T000000Z--0000000000000002.bts"

$B grade cls --json >grade.json 2>err.txt
rc=$?
ok "grade --json exits 0 with rejected files among the honest ($(cat err.txt))" [ $rc -eq 0 ]
cat >check.py <<'EOF'
import json, sys
me = sys.argv[1]
g = json.load(sys.stdin)
ok = lambda c, d: print(("PASS: " if c else "FAIL: ") + d)
ok(set(g) >= {"class", "submissions"} and g["class"] == "lab13", "the object has class and submissions")
s = g["submissions"]
ok(len(s) == 1, "one submission of the class (%d)" % len(s))
need = {"login", "lab", "file", "altered", "late", "answers"}
ok(all(need <= set(x) for x in s), "each submission has login, lab, file, altered, late, answers")
a = s[0]["answers"]
ok(all({"name", "value", "truth", "own", "mark"} <= set(x) for x in a), "each answer has name, value, truth, own, mark")
ok(s[0]["login"] == me and s[0]["lab"] == "free" and s[0]["altered"] is False and s[0]["late"] is False,
   "it is mine, on free, not altered, not late")
k = a[0]
ok(k["name"] == "K" and k["value"] == 2150 and abs(k["truth"] - 2100) < 1e-9 and k["mark"] == 1,
   "K = 2150 against the pinned 2100 (2.4 %%, within 3 %%): the mark (%s)" % k)
r = g.get("rejected", [])
ok(len(r) == 2 and any("class other" in x["why"] for x in r) and any("can read" in x["why"] for x in r),
   "the other class's file and the junk reported, not graded")
EOF
python3 check.py "$me" <grade.json >py.txt 2>&1 || echo "FAIL: check.py stopped" >>py.txt
cat py.txt
grep -q '^PASS' py.txt || fail "python read the JSON"
grep -q '^FAIL' py.txt && failures=$((failures + 1))

# a reading edited by hand, the file opened as one edited so: altered
f=$(ls cls/submit/"$me"--free--2026*--* | grep -v '000000000000000[12]')
sed 's/^num load_kg 3$/num load_kg 3.5/; s/^end-of-session crc32 .*/end-of-session/' "$f" \
	>"cls/submit/$me--free--20990101T000000Z--0000000000000003.bts"
$B grade cls --csv book.csv >table.txt 2>err.txt
rc=$?
ok "grade --csv exits 0" [ $rc -eq 0 ]
ok "the table says the latest is ALTERED" grep -q "^$me .*0/3 ALTERED" table.txt
ok "and why: the reading and the field" grep -q 'load_kg is 3.5 in the file, 3 by the log' table.txt
# (the free bench asks for K, wn and nu; these sessions answer K alone)
ok "the CSV: its header" grep -q '^login,free.file,free.K,free.K.mark,free.wn,free.wn.mark,free.nu,free.nu.mark,free.late,free.altered,marks,of' book.csv
ok "the CSV: my row, altered, no mark" grep -q "^$me,$me--free--20990101T000000Z--0000000000000003.bts,2150,0,,0,,0,0,1,0,3" book.csv
ok "feedback written for me" grep -q "NOT GRADED" "cls/feedback/$me.txt"
$B grade 2>err.txt
ok "grade with no DIR is a usage error" [ $? -eq 2 ]
$B grade nowhere 2>err.txt
ok "grade of a directory that is not a class says so ($(cat err.txt))" [ $? -eq 1 ]

# A second real account, as root (CI): its own row.
if [ "$(id -u)" -ne 0 ] || ! command -v useradd >/dev/null || ! command -v runuser >/dev/null; then
	echo "SKIP: a second account needs root, useradd and runuser"
else
	u=btg$$
	groupadd "$u-g" && useradd -M -N -g "$u-g" -d "$T/$u" "$u"
	trap 'userdel "$u" 2>/dev/null; groupdel "$u-g" 2>/dev/null; rm -rf "$T"' EXIT
	chmod 755 "$T"
	$B class init two --benches free --group "$u-g" >/dev/null 2>&1
	mkdir "$T/$u" && chown "$u:$u-g" "$T/$u"
	$B --class two run free -e "hang 1; record; hang 3; record; answer K 2000" -o mine.bts >/dev/null
	$B --class two submit mine.bts >/dev/null
	runuser -u "$u" -- env HOME="$T/$u" sh -c "cd '$T/$u' && '$B' --class '$T/two' run free \
		-e 'hang 1; record; hang 3; record; answer K 2000' -o s.bts >/dev/null &&
		'$B' --class '$T/two' submit s.bts >/dev/null" 2>err.txt
	ok "the second account submits ($(cat err.txt))" [ "$(ls two/submit | wc -l)" -eq 2 ]
	$B grade two --csv two.csv >two.txt 2>&1
	ok "two logins, two rows" [ "$(grep -c -e "^$me," -e "^$u," two.csv)" -eq 2 ]
	ok "neither altered (the file's owner is its login)" \
		sh -c "! grep -q ALTERED two.txt && [ \$(tr -d '\\r' <two.csv | grep -c ',0,0,[01],3\$') -eq 2 ]"
	# the second account's file given my login: someone else put it there
	uf=$(ls two/submit/"$u"--*)
	sed "s/^login $u\$/login $me/; s/^end-of-session crc32 .*/end-of-session/" "$uf" >forged.bts
	runuser -u "$u" -- sh -c "cat > '$T/two/submit/$me--free--20990101T000000Z--00000000000000ff.bts'" \
		<forged.bts
	$B grade two >two.txt 2>&1
	ok "a file of the second account's in my name is altered" \
		grep -q "belongs to $u, not to $me" two.txt
fi
finish
