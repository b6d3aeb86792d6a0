#!/bin/sh
# Regenerates docs/loads-references.md: the plate's transducer Cp against
# its like-for-like reference (the one-sided Wagner plate read by the same
# transducer) at 2-10 deg at l0 and l0/2, and the wedge benchmark's
# convergence tables (peak Cp, its position, the force coefficient) at 30
# and 20 deg. About an hour of two cores; the runs' own outputs stay in
# $OUT (default out/loads-references).
#
#   sh scripts/loads-references.sh                  # everything
#   STEPS=plate sh scripts/loads-references.sh      # only the plate tables
#   STEPS=ensemble sh scripts/loads-references.sh   # only the lattice-phase ensembles
set -eu
cd "$(dirname "$0")/.."
OUT=${OUT:-out/loads-references}
STEPS=${STEPS:-"plate ensemble wedge"}
JOBS=${JOBS:-2}
# HARNESS and EXAMPLE name prebuilt binaries (then nothing is built).
[ -n "${HARNESS:-}" ] || cargo build --release -p harness --bin harness --example plate_reference --example plate_ensemble
H=${HARNESS:-target/release/harness}
EXAMPLE=${EXAMPLE:-target/release/examples/plate_reference}
ENSEMBLE=${ENSEMBLE:-target/release/examples/plate_ensemble}
OFFSETS=0,0.25,0.5,0.75
mkdir -p "$OUT"
ANGLES="2 4 6 8 10"
END=0.06

if echo "$STEPS" | grep -q plate; then
    # The paper's plate (cases/plate.toml's values) at l0 and at l0/2
    # (every count in l0 doubled, as `harness converge` scales).
    for f in 1 2; do
        $EXAMPLE "$f" $END "$JOBS" $ANGLES > "$OUT/plate_factor$f.md"
    done
fi
if echo "$STEPS" | grep -q ensemble; then
    # The same plate started a quarter of l0 later, three times: the
    # readings' spread over the phase of the contact on the lattice; on the
    # case file's triangular pool and on the square lattice.
    mkdir -p "$OUT/square"
    sed -e 's/^lattice = "triangular"/lattice = "square"/' \
        -e 's/^side_height_l0 = 108 /side_height_l0 = 100 /' cases/plate.toml > "$OUT/square/plate.toml"
    grep -q '^lattice = "square"' "$OUT/square/plate.toml"
    MEMBERS_CSV="$OUT/ensemble_triangular.csv" CASE_FILE=cases/plate.toml \
        $ENSEMBLE 1 $END "$JOBS" $OFFSETS $ANGLES > "$OUT/ensemble_triangular.md"
    MEMBERS_CSV="$OUT/ensemble_square.csv" CASE_FILE="$OUT/square/plate.toml" \
        $ENSEMBLE 1 $END "$JOBS" $OFFSETS $ANGLES > "$OUT/ensemble_square.md"
fi
if echo "$STEPS" | grep -q wedge; then
    for d in 30 20; do
        "$H" --quiet --jobs "$JOBS" converge wedge --angle $d --out "$OUT/converge_wedge_${d}deg" > "$OUT/converge_wedge_${d}deg.txt"
    done
fi

doc=docs/loads-references.md
{
    echo "<!-- Written by scripts/loads-references.sh at $(git rev-parse --short HEAD) on $(date -u +%Y-%m-%d); do not edit by hand. -->"
    echo "# Loads against references that measure the same thing"
    echo
    echo "## The plate: transducer Cp against the one-sided Wagner plate read by the same transducer"
    echo
    echo "Each gauge's largest transducer reading (5 mm face, 0.1 ms first-order filter, as in \`cases/plate.toml\`) over 0.5 rho U^2, runs to $END s (the peaks come before), against the linear theory of the one-sided entry of the inclined plate in the same tank, with the jet-root inner solution, averaged over the same face and filtered the same way (\`harness::analysis::wagner_plate\`). Cells: MPS / reference / deviation. Gauge 0 is at -L (5 cm from the lower edge), 1 at the centre, 2 at +L (1 cm from the lower edge). The theory leaves out terms of relative order 3 tan(alpha)/4 (2.6 % at 2 deg, 13 % at 10 deg). Wall times: two runs at a time on a shared 2-core machine (not speed figures)."
    for f in 1 2; do
        [ -f "$OUT/plate_factor$f.md" ] || continue
        echo
        if [ "$f" = 1 ]; then echo "### l0 = 1 mm (the paper's resolution)"; else echo "### l0 = 0.5 mm"; fi
        echo
        cat "$OUT/plate_factor$f.md"
    done
    for lat in triangular square; do
        f="$OUT/ensemble_$lat.md"
        [ -f "$f" ] || continue
        echo
        if [ "$lat" = triangular ]; then
            echo "## The plate's readings over the phase of the contact on the lattice"
            echo
            echo "The same plate (l0 = 1 mm) started 0, 1/4, 1/2 and 3/4 l0 higher: the plate meets the water's particles at another phase of the lattice, the physics is the same (the contact only comes later). Per gauge: the mean of the four readings, their standard deviation and range, and the deviations of the mean and of the range from the like-for-like reference (\`harness/examples/plate_ensemble.rs\`). A single run's deviation is one draw from the range."
            echo
            echo "### The case file's triangular pool"
        else
            echo
            echo "### The square lattice (\`lattice = \"square\"\`, side walls 100 l0: the paper's 11 532 particles)"
        fi
        echo
        cat "$f"
    done
    echo
    echo "## The wedge benchmark"
    echo
    echo "A symmetric wedge entering calm water at a constant speed V, no gravity (\`cases/wedge.toml\`: l0 = 0.5 mm, a wedge 40 mm wide on each side in water 192 x 75 mm, 61 608 particles at 30 deg; \`harness wedge 30deg\`). The flow is self-similar: Cp along the face against x/(V t) and F/(rho V^3 t) do not change in time while the jet root is on the faces, so each instant's distribution is averaged over +-10 % of its time in x/(V t) (2 l0 bins, the two faces' mirror pairs averaged) and the force coefficient over every step from Wagner's wetted half-width c_W = 0.3 B to the last instant. References (\`harness::analysis::wedge\`): the exact similarity solution's peak Cp (Dobrovol'skaya 1969, as evaluated by Wang & Faltinsen 2017, Jain et al. 2022 table 1: 6.90 at 30 deg, 17.74 at 20 deg); the peak's position and the force have no exact value here (Zhao & Faltinsen 1993 tabulate them, not openly), so the position is given against Wagner's wetted half-width and the force against the modified Logvinovich model (Korobkin 2004, derived for the wedge: 17.79 at 30 deg, 48.47 at 20 deg) and Wagner's pi^3/(4 tan^2 beta) (23.25, 58.51). The tank raises a flat plate's added mass by about 6 % at the last instant (linear theory). Wagner's jet-root thickness c tan^2(beta)/(2 pi) at the last instant: 3.4 l0 at 30 deg, 1.3 l0 at 20 deg (at l0 = 0.5 mm). The runs below: the case file's l0 (the finest the harness's 64 000-particle capacity holds), coarser by sqrt 2 and 2, and l0 at half the step."
    for d in 30 20; do
        f="$OUT/converge_wedge_${d}deg/converge.md"
        [ -f "$f" ] || continue
        echo
        echo "## The wedge at $d deg: convergence in l0 and the step"
        echo
        cat "$f"
    done
} > "$doc"
echo "wrote $doc"
