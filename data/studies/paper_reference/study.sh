# The study's pins and its one test of what the set has left, sourced by continue.sh and
# finish.sh (run from the checkout's top).
study_rev=f9e6207                  # the build both jobs run: the set's cache keys depend on it
study_bin=build-study/build/repose
results_revision=a284bcfbcae5332f  # that build's results revision, for the report's --results-revision
# Prints the set's points still to run, checkpointed or failed (its dry run's lines); true when any are.
set_left() {
  "$study_bin" figures configs/figures/tradeoff.json --out runs/tradeoff/out --cache runs/tradeoff/cache \
    --dry-run 2>/dev/null | grep -E '^  point .* (to run|checkpoint|failed)'
}
