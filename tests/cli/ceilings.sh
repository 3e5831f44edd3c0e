# tests/cli/ceilings.sh - a bench whose tables outgrow what the runner
# holds (engine/lab.h: LAB_MAX_PARAMS, LAB_MAX_READOUTS, LAB_MAX_SCOPES), or
# whose schematic's struct is larger than a view takes (LAB_ART_MAX), does
# not compile, with a message naming the table, rather than being cut
# short at run time; one at the ceilings compiles. The tables are sized
# from the header's own constants, so this holds whatever they are raised to.
. "$(dirname "$0")/lib.sh"
root=$(pwd)
cc=${CC:-cc}

# builds NAME BODY: 0 when a file including engine/lab.h with BODY at file
# scope compiles; what the compiler said is in $T/NAME.err.
builds() {
	printf '#include "engine/lab.h"\n%s\n' "$2" >"$T/$1.c"
	$cc -std=c17 -Wall -Wextra -Werror -I"$root" -fsyntax-only "$T/$1.c" 2>"$T/$1.err"
}

# refused NAME BODY WORDS: 0 when BODY does not compile and the error says WORDS.
refused() {
	! builds "$1" "$2" && grep -q "$3" "$T/$1.err"
}

full='
static const lab_param params[LAB_MAX_PARAMS];
static const lab_readout readouts[LAB_MAX_READOUTS];
const lab_ops lab_full = {
	.params = params, .nparams = LAB_COUNT(params, LAB_MAX_PARAMS),
	.readouts = readouts, .nreadouts = LAB_COUNT(readouts, LAB_MAX_READOUTS),
	.nscopes = LAB_FIT(LAB_MAX_SCOPES, LAB_MAX_SCOPES),
};'
ok "a bench with as many parameters, readouts and scopes as the runner holds compiles" \
	builds full "$full"
ok "one parameter more does not, and the error names the table" \
	refused params "$(echo "$full" | sed 's/params\[LAB_MAX_PARAMS\]/params[LAB_MAX_PARAMS + 1]/')" \
	"params has more entries than LAB_MAX_PARAMS"
ok "one readout more does not" \
	refused readouts "$(echo "$full" | sed 's/readouts\[LAB_MAX_READOUTS\]/readouts[LAB_MAX_READOUTS + 1]/')" \
	"readouts has more entries than LAB_MAX_READOUTS"
ok "one scope more does not" \
	refused scopes "$(echo "$full" | sed 's/LAB_FIT(LAB_MAX_SCOPES,/LAB_FIT(LAB_MAX_SCOPES + 1,/')" \
	"is more than LAB_MAX_SCOPES"
art='
typedef struct art { unsigned char b[LAB_ART_MAX]; } art;
void put(lab_view *v, const art *a);
void put(lab_view *v, const art *a) { lab_art_put(v, a); }'
ok "a schematic struct as large as the view holds compiles" builds art "$art"
ok "one byte larger does not" \
	refused art1 "$(echo "$art" | sed 's/b\[LAB_ART_MAX\]/b[LAB_ART_MAX + 1]/')" \
	"larger than LAB_ART_MAX"
ok "the ceilings hold the coming benches: 30 parameters (modal), 4 scopes (servo's recorder)" \
	builds coming '_Static_assert(LAB_MAX_PARAMS >= 30 && LAB_MAX_SCOPES >= 4, "too low");'
finish
