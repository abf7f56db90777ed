#!/usr/bin/env bash
# Re-measure every figure of the README's "Figures" section (after scripts/install.sh).
#
# Each command prints its table and writes Markdown, CSV/JSONL and plots under runs/bench/.
# Interrupted ablations continue with --resume (the outcomes of another configuration, model,
# seed, observation space or code version are refused, and the message says which differs).
# On 2 CPU cores the whole set takes several hours; the sampling variants of the paper (about
# 9 s per decision with smollm2) dominate. Pass stage names to run only some:
#   bash scripts/figures.sh llm ablation-instruction ablation-relevant ablation-all episodes goals sim
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
I="${IALP:-.venv/bin/ialp}"
OUT="${OUT:-runs/bench}"  # where every stage writes (a fresh folder keeps older runs apart)
MODELS=(smollm2-135m gemma3-270m)
PAPER=(ialp no-feasibility no-optimal-selection)
LLM=(ialp+exhaustive llm)
stages=("$@")
[[ ${#stages[@]} -eq 0 ]] && stages=(llm ablation-instruction ablation-relevant ablation-all episodes goals sim)

for stage in "${stages[@]}"; do
  case "$stage" in
    llm)
      "$I" bench llm ;;
    ablation-instruction)  # the paper's observation space: objects from the instruction
      for m in "${MODELS[@]}"; do
        "$I" bench ablation --out "$OUT" --model "$m" --configs "${LLM[@]}" "${PAPER[@]}" --resume
      done ;;
    ablation-relevant)  # the objects of the gold goal and the reference plan (judge's data)
      for m in "${MODELS[@]}"; do
        "$I" bench ablation --out "$OUT" --model "$m" --objects relevant \
          --configs "${LLM[@]}" "${PAPER[@]}" \
          --resume
      done ;;
    ablation-all)  # every object of the room; prompts of ~5,000 tokens need a larger context
      for m in "${MODELS[@]}"; do
        "$I" bench ablation --out "$OUT" --model "$m" --objects all --configs llm "${PAPER[@]}" --resume \
          --llm-option n_ctx=8192
      done ;;
    episodes)  # the default planner beside the uniform, heuristic and classical baselines
      for m in "${MODELS[@]}"; do
        "$I" bench episodes --out "$OUT" --model "$m" --episodes 2
        "$I" bench episodes --model "$m" --episodes 2 --planner llm --no-baselines \
          --out "$OUT"/episodes-llm
      done ;;
    goals)
      for m in "${MODELS[@]}"; do "$I" bench goals --out "$OUT" --model "$m"; done ;;
    sim)  # the simulated room: its own figures, then episodes beside the symbolic world's
      "$I" bench sim --out "$OUT"
      "$I" bench episodes --world sim --world-option noise=true --episodes 5 \
        --out "$OUT"/sim-noise
      "$I" bench episodes --world sim --episodes 1 --out "$OUT"/sim-clean
      "$I" bench episodes --episodes 5 --out "$OUT"/symbolic
      "$I" bench episodes --world sim --world-option noise=true --episodes 2 --planner llm \
        --no-baselines --out "$OUT"/sim-llm ;;
    *)
      echo "unknown stage '$stage'; accepted: llm ablation-instruction ablation-relevant" \
        "ablation-all episodes goals sim" >&2
      exit 2 ;;
  esac
done
