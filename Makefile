# Tug of war: build, test, install.  `make` builds bin/tow; `make check` runs
# every test; `make tournament` runs the class tournament over entries/.
# Dependencies come from Debian (scripts/install-deps installs them).

CC      ?= cc
PREFIX  ?= /usr/local
OPT     ?= -O2 -g
# SUNDIALS 7 headers also want MPI's include path; harmless when absent.
MPI_CFLAGS := $(shell pkg-config --cflags mpi-c 2>/dev/null)
PKGS    := nlopt jansson nettle
CFLAGS  += -std=c11 $(OPT) -Wall -Wextra -Wshadow -Wno-unused-parameter \
           -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE \
           -Iengine -Iconstraints -Ibracket -Icli \
           $(MPI_CFLAGS) $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
LDLIBS  += -lsundials_arkode -lsundials_cvode $(shell pkg-config --libs $(PKGS) 2>/dev/null || echo -lnlopt -ljansson -lnettle) -lpthread -lm

ifeq ($(SANITIZE),1)
  OPT     = -O1 -g -fno-omit-frame-pointer
  CFLAGS  += -fsanitize=address,undefined -fno-sanitize-recover=undefined
  LDFLAGS += -fsanitize=address,undefined
  BUILD   := build/san
else
  BUILD   := build/rel
endif

LIB_SRC  := $(wildcard engine/*.c constraints/*.c bracket/*.c)
CLI_SRC  := $(wildcard cli/*.c)
TEST_SRC := $(wildcard tests/test_*.c)
LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ  := $(CLI_SRC:%.c=$(BUILD)/%.o)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
LIB      := $(BUILD)/libtow.a
TOW      := bin/tow

.PHONY: all check tournament install clean bench sweep deps fuzz

all: $(TOW)

# The Debian packages, installed when missing (quick when they are there).
DEPS_STAMP := build/.deps-ok
deps $(DEPS_STAMP): scripts/install-deps
	bash scripts/install-deps
	@mkdir -p build && touch $(DEPS_STAMP)

$(BUILD)/%.o: %.c $(wildcard engine/*.h constraints/*.h bracket/*.h cli/*.h) | $(DEPS_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@

$(LIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@
	ar rcs $@ $^

$(TOW): $(CLI_OBJ) $(LIB)
	@mkdir -p bin
	$(CC) $(LDFLAGS) -o $@ $(CLI_OBJ) $(LIB) $(LDLIBS)

$(BUILD)/tests/%: tests/%.c tests/testutil.h $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -Itests $(LDFLAGS) -o $@ $< $(LIB) $(LDLIBS) -lcmocka

# Unit tests (cmocka) then command-line tests (tests/cli/*.sh); one summary line.
check: $(TOW) $(TEST_BIN)
	@TOW=$(abspath $(TOW)) bash tests/run-all $(TEST_BIN)

tournament: $(TOW)
	$(TOW) tournament entries --out out

BENCH_BIN := $(patsubst tests/%.c,$(BUILD)/tests/%,$(wildcard tests/bench_*.c))

$(BUILD)/tests/bench_%: tests/bench_%.c tests/random_entry.h tests/engine_fixture.h $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -Itests $(LDFLAGS) -o $@ $< $(LIB) $(LDLIBS)

# Benchmarks print `name: value` figures (issue 7); they are not tests.
bench: $(TOW) $(BENCH_BIN)
	BUILD=$(BUILD) TOW=$(abspath $(TOW)) bash scripts/bench

# The randomized robustness sweep over the legal design space (issue 8).
PAIRS ?= 100000
sweep: $(BENCH_BIN)
	$(BUILD)/tests/bench_sweep $(PAIRS)

install: $(TOW)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/tow
	install -m 755 $(TOW) $(DESTDIR)$(PREFIX)/bin/tow
	cp -r constraints/rules.txt constraints/house.msl entries examples $(DESTDIR)$(PREFIX)/share/tow/ 2>/dev/null || true

clean:
	rm -rf build bin out
