#!/usr/bin/env bash
# Cross-platform regression check (see README, "Cross-platform regression").
#
# Builds `mps-core --features defmt` and the regression firmware
# (tests/firmware: a `block` and a `plate` binary) for the Cortex-M4F
# (thumbv7em-none-eabihf) and the soft-float Cortex-M3 (thumbv7m-none-eabi);
# for the Cortex-M4F also the matrix-free `block_lean` linked into 192 KiB of
# RAM and `plate_lean` linked into 1 MiB; and the minimal application
# `block_app` (tests/firmware/examples, profile `app`: opt-level "s") for the
# Cortex-M4F (and the Cortex-M3 with CROSS_CHECK_M3_APP=1), linked into
# 192 KiB. Prints each firmware's flash and static RAM
# and writes the footprint table (flash, RAM with the measured stack, the
# largest symbols) to target/cross-check/footprint.md; runs the firmwares
# under QEMU (mps2-an386 / mps2-an385), two at a time, each under a time
# limit, and checks that each one reports every variant identical to the
# golden table of mps-regression (tests/src/golden.rs), checkpoint by
# checkpoint, and the application's report identical to the host's run of
# it. The script also compares every digest line the firmware printed with
# the golden table itself. Fails when the application exceeds 64 KiB of
# flash or 192 KiB of RAM (statics and measured stack). Exits non-zero on any
# mismatch, build error, crash or timeout.
#
# Installs what is missing (Debian packages; needs root): rustc-web,
# cargo-web, rust-web-src (Rust 1.96 with the standard library's sources, for
# -Z build-std), rust-web-llvm (rust-lld), lld-22, qemu-system-arm,
# and binutils for the size report when there is no llvm-size-22.
#
# Environment: CROSS_CHECK_JOB_TIMEOUT (s, per QEMU job, default 900),
# CROSS_CHECK_JOBS (parallel QEMU jobs, default 2), CROSS_CHECK_M3_APP (1:
# also build the application for the Cortex-M3, for its size).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
FW="$ROOT/tests/firmware"
OUT="$FW/target/cross-check"
JOB_TIMEOUT=${CROSS_CHECK_JOB_TIMEOUT:-900}
JOBS=${CROSS_CHECK_JOBS:-2}
T0=$(date +%s)
say() { printf '[cross-check %4ds] %s\n' "$(($(date +%s) - T0))" "$*"; }

# ---------------------------------------------------------------- toolchain
# The host's toolchain (rustup's), for the log checker, before PATH changes.
HOST_PATH=$PATH
sysroot_has_src() {
    [ -x /usr/bin/rustc ] && [ -f "$(/usr/bin/rustc --print sysroot)/lib/rustlib/src/rust/library/core/Cargo.toml" ]
}
missing=()
[ -x /usr/bin/rustc ] || missing+=(rustc-web)
[ -x /usr/bin/cargo ] || missing+=(cargo-web)
sysroot_has_src || missing+=(rust-web-src)
command -v lld-22 >/dev/null || missing+=(lld-22)
command -v rust-lld >/dev/null || missing+=(rust-web-llvm) # rust-lld (recommended by rustc-web)
command -v qemu-system-arm >/dev/null || missing+=(qemu-system-arm)
if ! command -v llvm-size-22 >/dev/null && ! command -v llvm-size >/dev/null && ! command -v size >/dev/null \
    || ! command -v llvm-nm-22 >/dev/null && ! command -v llvm-nm >/dev/null && ! command -v nm >/dev/null; then
    missing+=(binutils)
fi
if [ ${#missing[@]} -gt 0 ]; then
    say "installing: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq "${missing[@]}" >/dev/null
fi
# Debian's toolchain (with the library sources) first; rustup's cargo has no
# Cortex-M targets here.
export PATH=/usr/bin:$PATH
CARGO=/usr/bin/cargo
command -v rust-lld >/dev/null || { echo "cross-check: rust-lld missing (package rust-web-llvm)" >&2; exit 1; }
SIZE=$(command -v llvm-size-22 || command -v llvm-size || command -v size)
NM=$(command -v llvm-nm-22 || command -v llvm-nm || command -v nm)
say "toolchain: $(/usr/bin/rustc --version), $(qemu-system-arm --version | head -1)"
export RUSTC_BOOTSTRAP=1 # for -Z build-std on a stable compiler
export CARGO_TERM_COLOR=never
unset CARGO_TARGET_DIR   # the firmware builds in tests/firmware/target
rm -rf "$OUT"
mkdir -p "$OUT"

build_firmware() { # target
    say "building the firmware for $1"
    (cd "$FW" && $CARGO build --quiet -Z build-std=core --release --target "$1")
}

# -------------------------------------------------------------- QEMU jobs
# job NAME TARGET BINARY MACHINE CPU
declare -A JOB_PID=()
declare -A JOB_START=()
FAILED=0
stop_jobs() { # on an early exit: stop the QEMU jobs still running (by their pid)
    local f
    for f in "$OUT"/*.pid; do
        [ -e "$f" ] && [ ! -e "${f%.pid}.rc" ] && kill "$(cat "$f")" 2>/dev/null || true
    done
}
trap stop_jobs EXIT
elf_of() { # BINARY TARGET
    if [ "$1" = block_app ]; then
        echo "$FW/target/$2/app/examples/block_app"
    else
        echo "$FW/target/$2/release/$1"
    fi
}
start_job() {
    local name=$1 target=$2 bin=$3 machine=$4 cpu=$5
    local elf
    elf=$(elf_of "$bin" "$target")
    say "start $name ($machine, $cpu, limit ${JOB_TIMEOUT}s)"
    (
        set +e
        s=$(date +%s)
        timeout "$JOB_TIMEOUT" qemu-system-arm -machine "$machine" -cpu "$cpu" -nographic \
            -semihosting-config enable=on,target=native -kernel "$elf" >"$OUT/$name.log" 2>&1 </dev/null &
        echo $! >"$OUT/$name.pid"
        wait $!
        echo $? >"$OUT/$name.rc"
        # Wall time, and the CPU time of QEMU (the second line of `times`,
        # the children of this subshell).
        times >"$OUT/$name.times"
        echo "$(($(date +%s) - s))s wall, $(sed -n 2p "$OUT/$name.times" | cut -d' ' -f1) CPU" >"$OUT/$name.time"
    ) &
    JOB_PID[$name]=$!
}
wait_for_slot() { # until fewer than JOBS jobs run
    while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do
        wait -n || true
    done
}
run_queue() { # JOB... (each "name,target,binary,machine,cpu")
    for j in "$@"; do
        wait_for_slot
        # shellcheck disable=SC2086
        start_job ${j//,/ }
    done
}

M4="thumbv7em-none-eabihf"
M3="thumbv7m-none-eabi"
# Longest first: the soft-float jobs take most of the time, so they start as
# soon as their build is done and the other builds overlap them.
build_firmware "$M3"
run_queue "m3-plate,$M3,plate,mps2-an385,cortex-m3" "m3-block,$M3,block,mps2-an385,cortex-m3"
build_firmware "$M4"
# mps-core with its defmt feature, for the Cortex-M4F: built through the
# firmware's `defmt` feature (library only), which reuses the firmware's
# build of `core` instead of building the standard library again.
say "building mps-core --features defmt for $M4"
(cd "$FW" && $CARGO build --quiet -Z build-std=core --release --target "$M4" --lib --features defmt)
say "mps-core --features defmt: built"
# The matrix-free block, linked into 192 KiB of RAM (statics and stack): the
# link fails if it does not fit, and its run checks the lean golden record.
say "building block_lean for $M4 into 192 KiB of RAM (feature ram192k)"
(cd "$FW" && $CARGO build --quiet -Z build-std=core --release --target "$M4" --bin block_lean --features ram192k)
# The matrix-free plate, linked into 1 MiB of RAM (an STM32H7-class part).
say "building plate_lean for $M4 into 1 MiB of RAM (feature ram1m)"
(cd "$FW" && $CARGO build --quiet -Z build-std=core --release --target "$M4" --bin plate_lean --features ram1m)
# The minimal application, size-optimised (profile `app`), into 192 KiB;
# for the Cortex-M3 too with CROSS_CHECK_M3_APP=1 (its size only: it is not
# run, and its build of `core` at opt-level "s" takes minutes, so CI leaves
# it out; docs/footprint.md quotes it from such a run).
APP_TARGETS="$M4"
[ "${CROSS_CHECK_M3_APP:-0}" = 1 ] && APP_TARGETS="$M4 $M3"
for target in $APP_TARGETS; do
    say "building the application block_app for $target (profile app, ram192k)"
    (cd "$FW" && $CARGO build --quiet -Z build-std=core --profile app --target "$target" --example block_app --features ram192k)
done

# ------------------------------------------------------------- size report
FIRMWARES="block/$M4 plate/$M4 block_lean/$M4 plate_lean/$M4 block_app/$M4 block/$M3 plate/$M3"
[ "${CROSS_CHECK_M3_APP:-0}" = 1 ] && FIRMWARES="$FIRMWARES block_app/$M3"
size_report() {
    printf '\n%-30s %10s %10s %10s %10s %10s %12s %12s\n' firmware .vector .text .rodata .data .bss "flash (B)" "RAM (B)"
    for fwt in $FIRMWARES; do
        "$SIZE" -A "$(elf_of "${fwt%/*}" "${fwt#*/}")" | awk -v name="$fwt" '
            $1 == ".vector_table" { vt = $2 } $1 == ".text" { t = $2 } $1 == ".rodata" { r = $2 }
            $1 == ".data" { d = $2 } $1 == ".bss" { b = $2 }
            END { printf "%-30s %10d %10d %10d %10d %10d %12d %12d\n", name, vt, t, r, d, b, vt + t + r + d, d + b }'
    done
    echo "flash = .vector_table + .text + .rodata (+ .data's load image); RAM = .data + .bss (static; the stack is the rest of the RAM region)"
    echo
}
size_report | tee "$OUT/sizes.txt"
# The solvers are `static`s of `Solver::new()`, which is all zero bits: they
# must be in .bss. A non-zero field would move megabytes into .data (and an
# initial image of them into flash).
if awk '$1 ~ /^(block|plate|block_lean|plate_lean|block_app)\// && $5 > 1024 { bad = 1; print "FAIL " $1 ": .data is " $5 " B (the solver static is not all zero bits)" } END { exit !bad }' "$OUT/sizes.txt"; then
    FAILED=1
fi

run_queue "m4-plate-lean,$M4,plate_lean,mps2-an386,cortex-m4" "m4-plate,$M4,plate,mps2-an386,cortex-m4" \
    "m4-app,$M4,block_app,mps2-an386,cortex-m4" "m4-block,$M4,block,mps2-an386,cortex-m4" \
    "m4-lean,$M4,block_lean,mps2-an386,cortex-m4"
wait
say "all QEMU jobs ended"

# ---------------------------------------------------------------- verdict
for name in m4-block m4-plate m4-lean m4-plate-lean m4-app m3-block m3-plate; do
    rc=$(cat "$OUT/$name.rc" 2>/dev/null || echo missing)
    t=$(cat "$OUT/$name.time" 2>/dev/null || echo '?')
    echo "== $name: exit status $rc, $t"
    grep -E '^(PASS|FAIL|SKIP|STACK|RESULT|APP)' "$OUT/$name.log" || true
    if [ "$rc" = 124 ]; then
        echo "   TIMEOUT after ${JOB_TIMEOUT}s"
    fi
    if [ "$rc" != 0 ]; then
        FAILED=1
        grep -vE '^(BAND|RUN|START|PASS|FAIL|SKIP|STACK|RESULT|APP)' "$OUT/$name.log" | tail -5 || true
    fi
done

# ---------------------------------------------------------- footprint table
# Flash and RAM per firmware and target, with the deepest stack each run
# measured (the firmware paints its free stack at start), and the largest
# symbols of the application and of the matrix-free plate.
job_of() { # FIRMWARE/TARGET -> the QEMU job that ran it ("" for none)
    case "$1" in
        block/$M4) echo m4-block ;; plate/$M4) echo m4-plate ;; block_lean/$M4) echo m4-lean ;;
        plate_lean/$M4) echo m4-plate-lean ;; block_app/$M4) echo m4-app ;;
        block/$M3) echo m3-block ;; plate/$M3) echo m3-plate ;; *) echo "" ;;
    esac
}
region_of() { # FIRMWARE -> RAM region (B)
    case "$1" in block_lean | block_app) echo 196608 ;; plate_lean) echo 1048576 ;; *) echo 4194304 ;; esac
}
footprint() {
    echo "| firmware | target | flash (B) | static RAM (B) | deepest stack (B) | RAM used (B) | RAM region (B) |"
    echo "| --- | --- | --- | --- | --- | --- | --- |"
    while read -r name _ _ _ _ _ flash ram; do
        local fw=${name%/*} target=${name#*/} job stack="-" used="-"
        job=$(job_of "$name")
        if [ -n "$job" ] && [ -f "$OUT/$job.log" ]; then
            stack=$(sed -nE 's/^STACK used=([0-9]+).*/\1/p; s/^APP .* stack=([0-9]+).*/\1/p' "$OUT/$job.log" | head -1)
            [ -n "$stack" ] && used=$((ram + stack)) || stack="-"
        fi
        echo "| $fw | $target | $flash | $ram | $stack | $used | $(region_of "$fw") |"
    done < <(grep -E '^(block|plate|block_lean|plate_lean|block_app)/' "$OUT/sizes.txt")
    local listed="block_app/$M4 plate_lean/$M4"
    [ "${CROSS_CHECK_M3_APP:-0}" = 1 ] && listed="block_app/$M4 block_app/$M3 plate_lean/$M4"
    for fwt in $listed; do
        echo
        local cpu=Cortex-M4F
        [ "${fwt#*/}" = "$M3" ] && cpu=Cortex-M3
        echo "Largest symbols of ${fwt%/*} on ${fwt#*/} ($cpu), from \`nm -S --size-sort\` (address, size in hex, section, name):"
        echo
        echo '```'
        "$NM" -S --size-sort -C "$(elf_of "${fwt%/*}" "${fwt#*/}")" | tail -12 | tac
        echo '```'
    done
}
footprint >"$OUT/footprint.md"
cat "$OUT/footprint.md"
# The application's budget (issue 13): 64 KiB of flash, 192 KiB of RAM
# with the stack it measured, on the Cortex-M4F.
if ! awk -F' *[|] *' -v fw="block_app" -v t="$M4" '$2 == fw && $3 == t {
        found = 1
        if ($4 > 65536) { print "FAIL block_app: flash " $4 " B > 64 KiB"; bad = 1 }
        if ($7 == "-" || $7 > 196608) { print "FAIL block_app: RAM " $7 " B (statics + stack) > 192 KiB or not measured"; bad = 1 }
    } END { exit !found || bad }' "$OUT/footprint.md"; then
    FAILED=1
fi

# Independent of the firmware's own verdict: every digest it printed must be
# the golden one, every checkpoint of the expected steps must be there, and
# each variant must have passed (tests/examples/check_logs.rs reads the
# golden table itself). Host build, in the workspace's own target folder.
(cd "$ROOT" && env -u RUSTC_BOOTSTRAP PATH="$HOST_PATH" CARGO_TARGET_DIR="$ROOT/target" \
    cargo run --quiet --release -p mps-regression --example check_logs -- "$OUT") || FAILED=1

say "done in $(($(date +%s) - T0))s"
if [ "$FAILED" != 0 ]; then
    echo "cross-check: FAILED (logs in $OUT)" >&2
    exit 1
fi
echo "cross-check: all variants identical on Cortex-M4F and Cortex-M3 (logs in $OUT)"
