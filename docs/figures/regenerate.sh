#!/usr/bin/env bash
# Regenerates every figure in docs/figures/ (each PNG with its SVG twin, plus the GIF) from the
# shipped scenes, with the commands README.md names next to each figure:
#   plot_*            magsheet run (frames_per_period = 40) + magsheet plot
#   sweep_*           magsheet sweep scenes/sweep_{floating,underwater}.toml
#   work_precision_*  magsheet convergence (RFT, 3 periods; SBT, 1 period)
#   track_ut_*        magsheet track scenes/track_ut.toml
#   mill_figS5        magsheet mill scenes/mill_figS5.toml
#   flow_fig13_*      magsheet run + magsheet flow, field ccw and cw
# Whole run: 7 to 8 minutes on the shared 2-core machine (each group prints its time). All but
# one group take seconds; work_precision_floating_sbt takes 6 to 7.5 minutes, nearly all of it in
# the study's two SBT reference runs (128 and 256 elements at rtol 1e-10, against which every
# error is measured: a shorter study would change the figure, so it is run in full).
#
# Usage: docs/figures/regenerate.sh [GROUP ...]   (from any directory)
#   GROUP: plot sweep work_precision track mill flow (default: all of them)
#   MAGSHEET_BIN: the binary (default: target/release/magsheet of this checkout)
# Works in a temporary directory; only the figures are copied into docs/figures/.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="${MAGSHEET_BIN:-$root/target/release/magsheet}"
case "$bin" in
/*) ;;
*/*) bin="$PWD/$bin" ;;
*) bin="$(command -v "$bin")" ;;
esac
if [[ ! -x "$bin" ]]; then
    echo "regenerate.sh: no magsheet binary at $bin (build it or set MAGSHEET_BIN)" >&2
    exit 1
fi
scenes="$root/scenes"
out="$here"
work="$(mktemp -d "${TMPDIR:-/tmp}/magsheet-figures.XXXXXX")"
trap 'rm -rf "$work"' EXIT
cd "$work"

# magsheet with its output in the log of the current group (printed when it fails); `msv` also
# shows stdout (the convergence tables the README quotes).
log="$work/log"
ms() {
    if ! "$bin" "$@" >>"$log" 2>&1; then
        echo "regenerate.sh: failed: magsheet $*" >&2
        tail -n 40 "$log" >&2
        exit 1
    fi
}
msv() {
    if ! "$bin" "$@" 2>>"$log" | tee -a "$log"; then
        echo "regenerate.sh: failed: magsheet $*" >&2
        tail -n 40 "$log" >&2
        exit 1
    fi
}

# Copies the named PNGs (and their SVG twins, or the GIF itself) from the work dir into docs/figures.
keep() {
    local f
    for f in "$@"; do
        cp "$work/$f" "$out/$f"
        if [[ "$f" == *.png ]]; then
            cp "$work/${f%.png}.svg" "$out/${f%.png}.svg"
        fi
    done
}

# Runs one figure group, printing what it makes and how long it took.
total_start=$SECONDS
step() {
    local name="$1"
    shift
    local start=$SECONDS
    echo "== $name ..." >&2
    "$@"
    echo "== $name: $((SECONDS - start)) s" >&2
}

fig_plot() {
    ms run "$scenes/run_floating_table1.toml" --quiet --set solver.frames_per_period=40 \
        -o plot_floating_table1.h5
    ms run "$scenes/run_underwater_clamped.toml" --quiet --set solver.frames_per_period=40 \
        -o plot_underwater_clamped.h5
    ms plot plot_floating_table1.h5 --out .
    ms plot plot_underwater_clamped.h5 --out .
    keep plot_floating_table1_shapes.png plot_floating_table1_kymograph.png \
        plot_floating_table1_animation.gif plot_underwater_clamped_thrust.png
}

fig_sweep() {
    ms sweep "$scenes/sweep_floating.toml" --quiet -o sweep_floating.h5
    ms sweep "$scenes/sweep_underwater.toml" --quiet -o sweep_underwater.h5
    keep sweep_floating_speed_vs_frequency.png sweep_floating_speed_vs_mu_omega.png \
        sweep_underwater_thrust_vs_frequency.png sweep_underwater_thrust_vs_mu_omega.png
}

fig_work_precision_floating() {
    msv convergence "$scenes/run_floating_table1.toml" --periods 3 \
        --plot work_precision_floating.png
    keep work_precision_floating.png
}

fig_work_precision_underwater() {
    msv convergence "$scenes/run_underwater_clamped.toml" --periods 3 \
        --plot work_precision_underwater.png
    keep work_precision_underwater.png
}

fig_work_precision_floating_sbt() {
    msv convergence "$scenes/run_floating_table1.toml" --fluid sbt \
        --plot work_precision_floating_sbt.png
    keep work_precision_floating_sbt.png
}

fig_track() {
    ms track "$scenes/track_ut.toml" --png track_ut
    keep track_ut_path.png track_ut_speed.png track_ut_deviation.png
}

fig_mill() {
    ms mill "$scenes/mill_figS5.toml" --png mill_figS5.png
    keep mill_figS5.png
}

fig_flow() {
    local sense
    for sense in ccw cw; do
        ms run "$scenes/flow_underwater_fig13.toml" --quiet --set "field.sense=$sense" \
            -o "fig13_$sense.h5"
        ms flow "fig13_$sense.h5" --plane y=0 --x -2mm:4.2mm:63 --z -2mm:2mm:41 \
            --png "flow_fig13_$sense.png"
    done
    keep flow_fig13_ccw.png flow_fig13_cw.png
}

groups=("$@")
if [[ ${#groups[@]} -eq 0 ]]; then
    groups=(plot sweep work_precision track mill flow)
fi
for g in "${groups[@]}"; do
    case "$g" in
    plot) step "plot_floating_table1_{shapes,kymograph,animation}, plot_underwater_clamped_thrust" fig_plot ;;
    sweep) step "sweep_floating_*, sweep_underwater_*" fig_sweep ;;
    work_precision)
        step work_precision_floating fig_work_precision_floating
        step work_precision_underwater fig_work_precision_underwater
        step work_precision_floating_sbt fig_work_precision_floating_sbt
        ;;
    work_precision_floating) step work_precision_floating fig_work_precision_floating ;;
    work_precision_underwater) step work_precision_underwater fig_work_precision_underwater ;;
    work_precision_floating_sbt) step work_precision_floating_sbt fig_work_precision_floating_sbt ;;
    track) step "track_ut_{path,speed,deviation}" fig_track ;;
    mill) step mill_figS5 fig_mill ;;
    flow) step "flow_fig13_{ccw,cw}" fig_flow ;;
    *)
        echo "regenerate.sh: unknown group $g (plot sweep work_precision track mill flow)" >&2
        exit 2
        ;;
    esac
done
echo "== all figures: $((SECONDS - total_start)) s, written to $out" >&2
