# benchtop - a virtual laboratory for mechanics of machines and vibration.
#
#   make          build ./benchtop (checks the libraries first: make deps)
#   make run      build and open the lab
#   make test     build and run every test; ends with "N passed, N failed"
#   make bench    speed, start-up and memory figures
#   make install  PREFIX=/usr/local DESTDIR= : the program, its three man pages and
#                 the benches' physics references (labs/*.md) in DOCDIR
#   SAN=1         build with -fsanitize=address,undefined
#   TSAN=1        build with -fsanitize=thread

PREFIX  ?= /usr/local
BINDIR  ?= $(PREFIX)/bin
MANDIR  ?= $(PREFIX)/share/man
DOCDIR  ?= $(PREFIX)/share/doc/benchtop
VERSION := 0.1.0

CC      ?= cc
PKGS    := ncursesw gsl zlib nettle
CSTD    := -std=c17 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE
WARN    := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes
OPT     ?= -O2 -g
CFLAGS  ?=
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null) \
              $(shell pkg-config --cflags readline 2>/dev/null)
PKG_LIBS   = $(shell pkg-config --libs $(PKGS) 2>/dev/null) \
              $(shell pkg-config --libs readline 2>/dev/null || echo -lreadline)
BUILD   := build
ifeq ($(SAN),1)
  OPT   := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined
  BUILD := build-san
endif
ifeq ($(TSAN),1)
  OPT   := -O1 -g -fsanitize=thread
  BUILD := build-tsan
endif
ALL_CFLAGS = $(CSTD) $(WARN) $(OPT) $(PKG_CFLAGS) -DBENCHTOP_VERSION='"$(VERSION)"' $(CFLAGS)
LIBS    = $(PKG_LIBS) -lpthread -lm

ENGINE  := $(wildcard engine/*.c)
LABS    := $(wildcard labs/*.c)
SAVES   := $(wildcard saves/*.c)
TUI     := $(wildcard tui/*.c)
CLI     := $(wildcard cli/*.c)
CORE    := $(ENGINE) $(LABS) $(SAVES)
CORE_O  := $(CORE:%.c=$(BUILD)/%.o)
APP_O   := $(CORE_O) $(TUI:%.c=$(BUILD)/%.o) $(CLI:%.c=$(BUILD)/%.o)
UNIT    := $(wildcard tests/unit/test_*.c)
UNIT_BIN := $(UNIT:tests/unit/%.c=$(BUILD)/tests/%)
# Each bench's physics and procedure reference, beside its code.
REFS    := $(wildcard labs/*.md)

PROG    := benchtop
ifneq ($(BUILD),build)
  PROG  := $(BUILD)/benchtop
endif
# The test build: benchtop with the hooks the screen tests drive (a fault
# in the engine thread, an autosave held half-way, a short autosave
# period), compiled in here only, so that the benchtop that is run or
# installed has none of them.
HOOKED    := engine/thread.c saves/autosave_writer.c tui/tui.c
HOOKED_O  := $(HOOKED:%.c=$(BUILD)/hooks/%.o)
TEST_PROG := $(BUILD)/benchtop-test

.PHONY: all deps run test bench install uninstall clean lint format units

all: $(BUILD)/.deps-ok $(PROG)

# The libraries and tools benchtop needs, as Debian/Ubuntu packages.
DEB_BUILD := build-essential pkg-config libncurses-dev libreadline-dev libgsl-dev zlib1g-dev nettle-dev
DEB_TEST  := tmux expect mandoc python3 locales
deps:
	@sh tests/deps.sh "$(DEB_BUILD)" "$(DEB_TEST)"

$(BUILD)/.deps-ok: tests/deps.sh
	@sh tests/deps.sh "$(DEB_BUILD)" ""
	@mkdir -p $(BUILD) && touch $@

# V=1 shows the whole command lines.
Q := $(if $(V),,@)

$(PROG): $(APP_O)
	@echo "  LD      $@"
	$(Q)$(CC) $(ALL_CFLAGS) -o $@ $(APP_O) $(LIBS)

$(TEST_PROG): $(filter-out $(HOOKED:%.c=$(BUILD)/%.o),$(APP_O)) $(HOOKED_O)
	@echo "  LD      $@"
	$(Q)$(CC) $(ALL_CFLAGS) -o $@ $^ $(LIBS)

$(BUILD)/hooks/%.o: %.c $(BUILD)/.deps-ok
	@mkdir -p $(dir $@)
	@echo "  CC      $< (test hooks)"
	$(Q)$(CC) $(ALL_CFLAGS) -DBENCHTOP_TEST_HOOKS -MMD -MP -c -o $@ $<

$(BUILD)/%.o: %.c $(BUILD)/.deps-ok
	@mkdir -p $(dir $@)
	@echo "  CC      $<"
	$(Q)$(CC) $(ALL_CFLAGS) -MMD -MP -c -o $@ $<

$(BUILD)/tests/%: tests/unit/%.c $(CORE_O)
	@mkdir -p $(dir $@)
	@echo "  CC/LD   $@"
	$(Q)$(CC) $(ALL_CFLAGS) -Itests -MMD -MP -MF $@.d -o $@ $< $(CORE_O) $(LIBS)

# Unit tests of the screen's parts (test_tui_*.c) link tui/ too; they draw
# into their own structures, never on a terminal.
TUI_O   := $(TUI:%.c=$(BUILD)/%.o)
$(BUILD)/tests/test_tui_%: tests/unit/test_tui_%.c $(CORE_O) $(TUI_O)
	@mkdir -p $(dir $@)
	@echo "  CC/LD   $@"
	$(Q)$(CC) $(ALL_CFLAGS) -Itests -MMD -MP -MF $@.d -o $@ $< $(CORE_O) $(TUI_O) $(LIBS)

units: $(UNIT_BIN)

run: all
	./$(PROG)

# The test tools are checked after the build, not beside it: under -j2 a
# `deps` prerequisite ran next to .deps-ok's and the two apt-gets fought
# over dpkg's lock.
test: $(PROG) $(TEST_PROG) $(UNIT_BIN)
	@sh tests/deps.sh "$(DEB_BUILD)" "$(DEB_TEST)"
	@sh tests/run-tests.sh "$(BUILD)" "$(PROG)"

BENCH_BIN := $(patsubst tests/bench/%.c,$(BUILD)/tests/%,$(wildcard tests/bench/bench_*.c))

bench: all $(BENCH_BIN)
	@sh tests/bench.sh "$(BUILD)" "$(PROG)"

$(BUILD)/tests/bench_%: tests/bench/bench_%.c $(CORE_O)
	@mkdir -p $(dir $@)
	$(Q)$(CC) $(ALL_CFLAGS) -Itests -o $@ $< $(CORE_O) $(LIBS)

install: all
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5 \
	  $(DESTDIR)$(MANDIR)/man7 $(DESTDIR)$(DOCDIR)
	install -m 755 $(PROG) $(DESTDIR)$(BINDIR)/benchtop
	install -m 644 man/benchtop.1 $(DESTDIR)$(MANDIR)/man1/benchtop.1
	install -m 644 man/benchtop-session.5 $(DESTDIR)$(MANDIR)/man5/benchtop-session.5
	install -m 644 man/benchtop-class.7 $(DESTDIR)$(MANDIR)/man7/benchtop-class.7
	install -m 644 $(REFS) $(DESTDIR)$(DOCDIR)

uninstall:
	rm -f $(DESTDIR)$(BINDIR)/benchtop $(DESTDIR)$(MANDIR)/man1/benchtop.1 \
	      $(DESTDIR)$(MANDIR)/man5/benchtop-session.5 \
	      $(DESTDIR)$(MANDIR)/man7/benchtop-class.7 \
	      $(addprefix $(DESTDIR)$(DOCDIR)/,$(notdir $(REFS)))
	rmdir $(DESTDIR)$(DOCDIR) 2>/dev/null || true

lint:
	cppcheck --quiet --enable=warning,performance,portability --std=c11 \
	  --suppress=missingIncludeSystem --error-exitcode=1 engine labs saves tui cli
	mandoc -Tlint -W warning man/benchtop.1 man/benchtop-session.5 man/benchtop-class.7

# The tree is close to .clang-format, not formatted by it: format what you
# write, not everyone's files.   make format FILES="labs/gear.c labs/gear.h"
format:
	@if [ -z "$(FILES)" ]; then echo 'make format FILES="..." (the files you wrote)'; \
	else clang-format -i $(FILES); fi

clean:
	rm -rf build build-san build-tsan benchtop

-include $(APP_O:.o=.d) $(HOOKED_O:.o=.d) $(UNIT_BIN:=.d)
