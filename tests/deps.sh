#!/bin/sh
# tests/deps.sh BUILD_PKGS TEST_PKGS - make sure the libraries and tools are
# there; install what is missing with apt-get when we are root (or sudo works
# without a password), otherwise stop with the exact line to type.
build_pkgs=$1
test_pkgs=$2
missing=""

have_pc() { pkg-config --exists "$1" 2>/dev/null; }
have_cmd() { command -v "$1" >/dev/null 2>&1; }

have_cmd cc || missing="$missing build-essential"
have_cmd pkg-config || missing="$missing pkg-config"
have_pc ncursesw || missing="$missing libncurses-dev"
have_pc gsl || missing="$missing libgsl-dev"
have_pc zlib || missing="$missing zlib1g-dev"
have_pc nettle || missing="$missing nettle-dev"
{ have_pc readline || [ -f /usr/include/readline/readline.h ]; } || missing="$missing libreadline-dev"
for p in $test_pkgs; do
	case $p in
	# the locale sources localedef builds a test's comma locale from
	locales) [ -f /usr/share/i18n/locales/de_DE ] || missing="$missing $p" ;;
	*) have_cmd "$p" || missing="$missing $p" ;;
	esac
done
[ -z "$missing" ] && exit 0

line="apt-get install -y$missing"
if [ "$(id -u)" = 0 ] && have_cmd apt-get; then
	echo "deps: installing$missing"
	export DEBIAN_FRONTEND=noninteractive
	apt-get update -qq >/dev/null 2>&1
	apt-get install -y -qq $missing >/dev/null || { echo "deps: failed: $line" >&2; exit 1; }
elif have_cmd sudo && sudo -n true 2>/dev/null && have_cmd apt-get; then
	echo "deps: installing$missing (sudo)"
	sudo -n apt-get update -qq >/dev/null 2>&1
	sudo -n env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing >/dev/null ||
		{ echo "deps: failed: sudo $line" >&2; exit 1; }
else
	echo "benchtop needs:$missing" >&2
	echo "install them with:  sudo $line" >&2
	exit 1
fi
