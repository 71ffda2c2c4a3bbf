# Tug of war: build, test, install.  `make` builds bin/tow; `make check` runs
# every test; `make tournament` runs the class tournament over entries/.
# Dependencies come from Debian (scripts/install-deps installs them).

CC      ?= cc
PREFIX  ?= /usr/local
OPT     ?= -O3 -g
# SUNDIALS 7 headers also want MPI's include path; harmless when absent.
MPI_CFLAGS := $(shell pkg-config --cflags mpi-c 2>/dev/null)
PKGS    := nlopt jansson nettle libmicrohttpd icu-uc icu-i18n
CFLAGS  += -std=c11 $(OPT) -ffp-contract=off -Wall -Wextra -Wshadow -Wno-unused-parameter \
           -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -MMD -MP \
           $(MPI_CFLAGS) $(shell pkg-config --cflags $(PKGS) 2>/dev/null)

# The layers, lowest first (docs/architecture.md). Each folder is compiled
# with the include paths of itself and the layers below it only, so a file
# that reaches up to a later stage's header does not build. The tests and
# the generated files see every layer.
LAYERS  := util plot function msl engine constraints entry match bracket design study report \
           server cli
layer_inc = $(addprefix -I,$(wordlist 1,$(1),$(LAYERS)))
ALL_INC := $(addprefix -I,$(LAYERS))
OTHER_LIBS := $(shell pkg-config --libs $(PKGS) 2>/dev/null || echo -lnlopt -ljansson -lnettle -lmicrohttpd -licui18n -licuuc -licudata) -lpthread -lm

# SUNDIALS (issue 27, docs/sundials.md): Debian's library is built without
# optimization, so scripts/build-sundials (run by scripts/install-deps)
# builds ARKODE and CVODE from Debian's own source package, optimized and
# hardened, static, into build/sundials. It is linked when it is there
# (build/sundials/sundials.mk), Debian's otherwise; `make SUNDIALS=system`
# forces Debian's, with its objects in build/sys (build/san-sys). Either
# way the results are the same bits (tests/cli/test_sundials.sh).
SUNDIALS ?= auto
SUNDIALS_DIR := build/sundials
ifneq ($(SUNDIALS),system)
  -include $(SUNDIALS_DIR)/sundials.mk
endif
SYSTEM_SUNDIALS_LIBS := -lsundials_arkode -lsundials_cvode
SYSTEM_SUNDIALS_DESC := $(shell dpkg-query -W -f='$${Version}' libsundials-dev 2>/dev/null), \
  system (Debian libsundials-dev, built without optimization)
ifdef SUNDIALS_PRIVATE_VERSION
  SUNDIALS_USED  := private
  SUNDIALS_LIBS  := $(SUNDIALS_DIR)/lib/libsundials_arkode.a $(SUNDIALS_DIR)/lib/libsundials_cvode.a
  SUNDIALS_DESC  := $(SUNDIALS_PRIVATE_VERSION), private (build/sundials), $(SUNDIALS_PRIVATE_FLAGS)
  CFLAGS         += -I$(SUNDIALS_DIR)/include
else
  SUNDIALS_USED  := system
  SUNDIALS_LIBS  := $(SYSTEM_SUNDIALS_LIBS)
  SUNDIALS_DESC  := $(SYSTEM_SUNDIALS_DESC)
endif
LDLIBS  += $(SUNDIALS_LIBS) $(OTHER_LIBS)

SYS_SUFFIX := $(if $(filter system,$(SUNDIALS)),-sys)
ifeq ($(SANITIZE),1)
  OPT     = -O1 -g -fno-omit-frame-pointer
  CFLAGS  += -fsanitize=address,undefined -fno-sanitize-recover=undefined
  LDFLAGS += -fsanitize=address,undefined
  BUILD   := build/san$(SYS_SUFFIX)
else
  BUILD   := $(if $(SYS_SUFFIX),build/sys,build/rel)
endif
# Which SUNDIALS a build folder's objects were compiled against: rewritten
# only when that changes (e.g. the private build appears), and every object
# depends on it, so a folder never mixes the two.
SUNDIALS_ID := $(BUILD)/sundials.id
ifeq ($(filter clean distclean,$(MAKECMDGOALS)),)
  $(shell mkdir -p $(BUILD) && { echo '$(SUNDIALS_DESC)' | cmp -s - $(SUNDIALS_ID) || \
    echo '$(SUNDIALS_DESC)' > $(SUNDIALS_ID); })
endif

# (after BUILD is set: the patterns name its folders)
$(foreach i,$(shell seq 1 $(words $(LAYERS))),\
  $(eval $(BUILD)/$(word $(i),$(LAYERS))/%.o: LAYER_INC := $(call layer_inc,$(i))))

LIB_SRC  := $(foreach d,$(filter-out cli,$(LAYERS)),$(wildcard $(d)/*.c))
CLI_SRC  := $(wildcard cli/*.c)
TEST_SRC := $(wildcard tests/test_*.c)
LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/%.o)
# Files kept as files and compiled in as data (scripts/embed-pages), so they
# ship inside bin/tow: the server's HTML templates (server/pages/), and the
# report pages' scripts and style (report/page/), so a page stays one
# self-contained file and nobody copies JavaScript into C strings by hand.
PAGES    := $(sort $(wildcard server/pages/*))
PAGES_C  := $(BUILD)/gen/server_pages.c
PAGES_O  := $(BUILD)/gen/server_pages.o
ASSETS   := $(sort $(wildcard report/page/*.js report/page/*.css))
ASSETS_C := $(BUILD)/gen/report_assets.c
ASSETS_O := $(BUILD)/gen/report_assets.o
LIB_OBJ  += $(PAGES_O) $(ASSETS_O)
CLI_OBJ  := $(CLI_SRC:%.c=$(BUILD)/%.o)
# bin/tow's main is cli/main.c; bin/tow-mpi links the same commands with its own.
CLI_CMD_OBJ := $(filter-out $(BUILD)/cli/main.o,$(CLI_OBJ))
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
LIB      := $(BUILD)/libtow.a
# The sanitized build has its own program, so it never overwrites the release one.
TOW      := bin/tow$(if $(filter 1,$(SANITIZE)),-san)

# ---- bin/tow-mpi (issue 16): the same commands, matches over MPI ranks ----
# Built with Open MPI's compiler wrapper; only mpi/ includes mpi.h, and
# bin/tow never links MPI. Skipped (with a note) where mpicc is missing.
MPICC    ?= mpicc
HAVE_MPI := $(shell command -v $(MPICC) > /dev/null 2>&1 && echo 1)
MPI_SRC  := $(wildcard mpi/*.c)
MPI_OBJ  := $(MPI_SRC:%.c=$(BUILD)/%.o)
MPI_BACKEND_OBJ := $(filter-out $(BUILD)/mpi/tow_mpi_main.o,$(MPI_OBJ))
TOW_MPI  := bin/tow-mpi$(if $(filter 1,$(SANITIZE)),-san)
# The backend's own test, run under mpirun by tests/cli/test_mpi.sh.
MPI_TEST := $(BUILD)/tests/mpi/test_mpi_backend
MPI_PROGS := $(if $(HAVE_MPI),$(TOW_MPI) $(MPI_TEST))

.PHONY: all check tournament install clean distclean bench sweep deps fuzz mutate

all: $(TOW) $(if $(HAVE_MPI),$(TOW_MPI),)

# The Debian packages, installed when missing (quick when they are there),
# and the private SUNDIALS. The stamp is included, so make runs it first
# and reads this file again: the build below then sees build/sundials.
DEPS_STAMP := build/.deps-ok
deps $(DEPS_STAMP): scripts/install-deps scripts/build-sundials
	bash scripts/install-deps
	@mkdir -p build && touch $(DEPS_STAMP)
ifeq ($(filter clean distclean deps,$(MAKECMDGOALS)),)
  include $(DEPS_STAMP)
endif

# Header dependencies come from the compiler (-MMD -MP: build/.../X.d).
$(BUILD)/%.o: %.c $(SUNDIALS_ID) | $(DEPS_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(LAYER_INC) -c $< -o $@

# `tow --version` says which SUNDIALS built the program.
$(BUILD)/cli/tow.o: CFLAGS += -DTOW_SUNDIALS='"$(SUNDIALS_DESC)"'

$(PAGES_C): $(PAGES) scripts/embed-pages
	@mkdir -p $(dir $@)
	bash scripts/embed-pages $@ $(PAGES)

$(PAGES_O): $(PAGES_C) | $(DEPS_STAMP)
	$(CC) $(CFLAGS) $(ALL_INC) -c $< -o $@

$(ASSETS_C): $(ASSETS) scripts/embed-pages
	@mkdir -p $(dir $@)
	bash scripts/embed-pages --include page_assets.h --type tow_report_asset \
	  --table tow_report_assets $@ $(ASSETS)

$(ASSETS_O): $(ASSETS_C) | $(DEPS_STAMP)
	$(CC) $(CFLAGS) $(ALL_INC) -c $< -o $@

$(LIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@
	ar rcs $@ $^

$(TOW): $(CLI_OBJ) $(LIB) $(filter %.a,$(SUNDIALS_LIBS))
	@mkdir -p bin
	$(CC) $(LDFLAGS) -o $@ $(CLI_OBJ) $(LIB) $(LDLIBS)

# With the private SUNDIALS: the same objects linked with Debian's library
# (only cli/tow.o again, for its --version), so tests/cli/test_sundials.sh
# can compare the two programs' results bit for bit. Cheap: one link.
SYS_TOW := $(if $(filter private,$(SUNDIALS_USED)),$(BUILD)/sys/tow)
$(BUILD)/sys/cli/tow.o: cli/tow.c $(SUNDIALS_ID) | $(DEPS_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -DTOW_SUNDIALS='"$(SYSTEM_SUNDIALS_DESC)"' $(ALL_INC) -c $< -o $@

$(BUILD)/sys/tow: $(filter-out $(BUILD)/cli/tow.o,$(CLI_OBJ)) $(BUILD)/sys/cli/tow.o $(LIB)
	$(CC) $(LDFLAGS) -o $@ $^ $(SYSTEM_SUNDIALS_LIBS) $(OTHER_LIBS)

$(BUILD)/mpi/%.o: mpi/%.c $(SUNDIALS_ID) | $(DEPS_STAMP)
	@mkdir -p $(dir $@)
	$(MPICC) $(CFLAGS) $(ALL_INC) -Impi -c $< -o $@

$(TOW_MPI): $(MPI_OBJ) $(CLI_CMD_OBJ) $(LIB) $(filter %.a,$(SUNDIALS_LIBS))
	@mkdir -p bin
	$(MPICC) $(LDFLAGS) -o $@ $(MPI_OBJ) $(CLI_CMD_OBJ) $(LIB) $(LDLIBS)

$(MPI_TEST): tests/mpi/test_mpi_backend.c $(MPI_BACKEND_OBJ) $(LIB) $(wildcard mpi/*.h)
	@mkdir -p $(dir $@)
	$(MPICC) $(CFLAGS) $(ALL_INC) -Impi -Itests $(LDFLAGS) -o $@ $< $(MPI_BACKEND_OBJ) $(LIB) $(LDLIBS)

$(BUILD)/tests/%: tests/%.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(ALL_INC) -Itests $(LDFLAGS) -o $@ $< $(LIB) $(LDLIBS) -lcmocka

# Unit tests (cmocka) then command-line tests (tests/cli/*.sh); one summary line.
# DIFF_FILES: size of the check-versus-tournament differential test (the full
# 100,000 runs in `make sweep`); smaller under the sanitizers, which are slower.
DIFF_FILES ?= $(if $(filter 1,$(SANITIZE)),4000,20000)
check: $(TOW) $(TEST_BIN) $(MPI_PROGS) $(SYS_TOW)
	@TOW=$(abspath $(TOW)) TOW_DIFF_FILES=$(DIFF_FILES) \
	  TOW_SYSTEM_SUNDIALS=$(if $(SYS_TOW),$(abspath $(SYS_TOW))) \
	  TOW_MPI=$(if $(HAVE_MPI),$(abspath $(TOW_MPI))) \
	  TOW_MPI_TEST=$(if $(HAVE_MPI),$(abspath $(MPI_TEST))) bash tests/run-all $(TEST_BIN)

# `make mutate [ONLY="ID ..."]` (issue 29): each deliberate bug of
# tests/mutations.txt applied alone in a scratch copy of this tree under
# $TMPDIR, rebuilt, the tests run until the first that fails; a table of
# which test caught each, exit 1 if one survived. Not part of `make check`
# (a minute or more per mutation).
mutate:
	@MUTATE_TARGETS="$(TOW) $(TEST_BIN) $(MPI_PROGS) $(SYS_TOW)" MUTATE_SYS_TOW="$(SYS_TOW)" \
	  MUTATE_MPI="$(if $(HAVE_MPI),$(TOW_MPI))" MUTATE_MPI_TEST="$(if $(HAVE_MPI),$(MPI_TEST))" \
	  TOW_DIFF_FILES=$(DIFF_FILES) bash scripts/mutate tests/mutations.txt $(ONLY)

tournament: $(TOW)
	$(TOW) tournament entries --out out

BENCH_BIN := $(patsubst tests/%.c,$(BUILD)/tests/%,$(wildcard tests/bench_*.c))

$(BUILD)/tests/bench_%: tests/bench_%.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(ALL_INC) -Itests $(LDFLAGS) -o $@ $< $(LIB) $(LDLIBS)

# The server's load driver is an HTTP client: libcurl.
$(BUILD)/tests/bench_serve $(BUILD)/tests/bench_serve_attack: \
  LDLIBS += $(shell pkg-config --libs libcurl 2>/dev/null || echo -lcurl)

# Benchmarks print `name: value` figures (issues 7, 15); they are not tests.
bench: $(TOW) $(BENCH_BIN) $(MPI_PROGS)
	BUILD=$(BUILD) TOW=$(abspath $(TOW)) TOW_MPI=$(if $(HAVE_MPI),$(abspath $(TOW_MPI))) \
	  bash scripts/bench

# The robustness sweeps (issues 8, 12 and 17), one after the other (run it
# with `nice`): PAIRS random legal pairs, PAIRS pairs from the corners of the
# attacker's space (floor-touching tendons, smallest forces, 999 points),
# the three NLopt adversarial searches for SECONDS each (events and steps per
# match; x(1) error at the default tolerance against rtol 1e-12; that error
# over the certification's a priori bound), NEAR_TIES constructed near-ties
# certified against rtol 1e-12, and the check-versus-tournament differential
# test at full size (issue 12). THREADS limits the sweeps' threads (default:
# all cores). Every figure is a `name: value` line; any failure makes the
# target fail.
PAIRS ?= 100000
NEAR_TIES ?= 1000
THREADS ?= 0
SWEEP_DIFF_FILES ?= 100000
SEARCH_SECONDS = $(if $(filter command line environment,$(origin SECONDS)),$(SECONDS),3600)
sweep: $(BENCH_BIN) $(BUILD)/tests/test_differential
	$(BUILD)/tests/bench_sweep $(PAIRS) 1000000 random $(THREADS)
	$(BUILD)/tests/bench_sweep $(PAIRS) 2000000 corners $(THREADS)
	$(BUILD)/tests/bench_adversary events $(SEARCH_SECONDS) 17 $(BUILD)/adversary
	$(BUILD)/tests/bench_adversary error $(SEARCH_SECONDS) 101 $(BUILD)/adversary
	$(BUILD)/tests/bench_adversary bound $(SEARCH_SECONDS) 202 $(BUILD)/adversary
	$(BUILD)/tests/bench_near_ties $(NEAR_TIES)
	TOW_DIFF_FILES=$(SWEEP_DIFF_FILES) $(BUILD)/tests/test_differential

install: $(TOW) $(if $(HAVE_MPI),$(TOW_MPI),)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/tow
	install -m 755 $(TOW) $(DESTDIR)$(PREFIX)/bin/tow
	cp -r constraints/rules.txt constraints/house.msl constraints/population entries examples $(DESTDIR)$(PREFIX)/share/tow/

# clean keeps the private SUNDIALS (build/sundials, its apt lists in
# build/apt): it depends on nothing here, and rebuilding it costs a
# minute of CPU. distclean removes it too.
clean:
	rm -rf bin out
	@[ ! -d build ] || find build -mindepth 1 -maxdepth 1 ! -name sundials ! -name apt -exec rm -rf {} +

distclean:
	rm -rf build bin out

# ---- Fuzzing (issue 8) --------------------------------------------------
# `make fuzz SECONDS=N`: the libFuzzer target tests/fuzz/fuzz_msl.c (reader,
# rules check, model builder) built with clang and ASan + UBSan, run for N
# seconds in ONE process (one core). New inputs go to build/fuzz/corpus, a
# crasher to tests/fuzz/regressions/ (commit it: test_hostile.sh replays
# every file there). Needs clang and libclang-rt-dev; CI does not run it.
FUZZ_CC   ?= clang
SECONDS   ?= 60
FUZZ_DIR  := build/fuzz
FUZZ_SRC  := $(foreach d,util function msl engine constraints entry match bracket design,$(wildcard $(d)/*.c))
FUZZ_OBJ  := $(FUZZ_SRC:%.c=$(FUZZ_DIR)/%.o)
FUZZ_BIN  := $(FUZZ_DIR)/fuzz_msl
FUZZ_SAN  := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
FUZZ_SEED := $(wildcard entries examples tests/msl tests/rules tests/hostile tests/fuzz/regressions)
FUZZ_ARGS ?= -max_len=16384 -timeout=10 -rss_limit_mb=2048

$(FUZZ_DIR)/%.o: %.c | $(DEPS_STAMP)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(CFLAGS) $(ALL_INC) -O1 -g $(FUZZ_SAN) -fsanitize=fuzzer-no-link -c $< -o $@

$(FUZZ_BIN): tests/fuzz/fuzz_msl.c $(FUZZ_OBJ)
	$(FUZZ_CC) $(CFLAGS) $(ALL_INC) -O1 -g $(FUZZ_SAN) -fsanitize=fuzzer \
	  -DTOW_FUZZ_RULES='"$(abspath constraints/rules.txt)"' \
	  -DTOW_FUZZ_HOUSE='"$(abspath constraints/house.msl)"' -o $@ $^ $(LDLIBS)

fuzz: $(FUZZ_BIN)
	@mkdir -p $(FUZZ_DIR)/corpus tests/fuzz/regressions
	$(FUZZ_BIN) $(FUZZ_ARGS) -dict=tests/fuzz/msl.dict -max_total_time=$(SECONDS) \
	  -print_final_stats=1 -artifact_prefix=tests/fuzz/regressions/ \
	  $(FUZZ_DIR)/corpus $(FUZZ_SEED)

# The header dependencies the compiler wrote (-MMD -MP), one .d beside each object.
-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
