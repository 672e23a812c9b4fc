#!/bin/bash
# The Table 1 sheet's stored Navier-Stokes outputs from a finished (or partial) study in WORK:
# swimmer_thrust_table1.csv (run_study.py table), the model's 2-D limit curves WORK/model_t1.csv and
# WORK/thinned_t1.csv (towed_sheet_model, 0.5 to 90 mm/s) and swimmer_thrust_table1.png (plot.py).
# Usage: bench/ns_swimmer/table1_outputs.sh WORK [TOWED_SHEET_MODEL_BINARY]
# (without the binary: cargo run --release --example towed_sheet_model). Python: $PYTHON or python3.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=$(cd "$1" && pwd)
py=${PYTHON:-python3}
if [ $# -ge 2 ]; then model=("$2"); else model=(cargo run --release --example towed_sheet_model --); fi
speeds=$(seq -f "%.4fe-3" 0.5 0.5 90 | paste -sd,)
parts=$'the 2-D limit\'s normal load falls short of the pressure thrust\n(its added mass: -0.87 mN/m); the NS viscous drag is flatter in U'
cd "$here"
"$py" run_study.py table kinematics_table1.csv "$work" swimmer_thrust_table1.csv --study-speed 0.26 --steps 64
"${model[@]}" kinematics_table1.csv "$speeds" --csv "$work/model_t1.csv" | tail -1
"${model[@]}" kinematics_table1.csv "$speeds" --csv "$work/thinned_t1.csv" --wave-thinned | tail -1
"$py" plot.py swimmer_thrust_table1.csv "$work/model_t1.csv" swimmer_thrust_table1.png \
  --model-speed 0.0529294 --length 4.59e-3 --thinned "$work/thinned_t1.csv" --sheet "Table 1 sheet" \
  --label-x 0.62 --parts-title "$parts"
