#!/usr/bin/env bash
# bench/physics_rate: bad options are refused with exit 2 and a message naming the option or field.
set -u
exe="$1"
source "$(dirname "$0")/expect_refusal.sh"
expect_refusal "--runs: expected an integer, got 'abc'" --runs abc
expect_refusal "--runs: expected a count >= 1, got '0'" --runs 0
expect_refusal "--time: expected a finite number, got 'nan'" --time nan
expect_refusal "--seed: expected a seed >= 0, got '-3'" --seed -3
expect_refusal "--circle-weight: expected a finite number, got '1x'" --circle-weight 1x
expect_refusal "--fallbacks needs two comma-separated counts" --fallbacks 1
expect_refusal "--mass needs a value" --mass
expect_refusal "usage: physics_rate" --bogus
# values the library rejects: its error, naming the field
one=(--runs 1 --scenes shape_box --scorers epsilon)
expect_refusal "fallbackPinches must be >= 0, got -1" "${one[@]}" --fallback-pinches -1
expect_refusal "ApproachOptions.circlePreshapeWeight" "${one[@]}" --circle-weight -1
expect_refusal "nosuch.yaml: cannot open scene file" --runs 1 --scenes nosuch --scorers epsilon
expect_refusal "unknown grasp scorer 'bogus'" --runs 1 --scenes shape_box --scorers bogus
# scene names are looked up under scenes/ and then scenes/motion_bench_maker/ (the scorer is refused after the load)
expect_refusal "unknown grasp scorer 'bogus'" --runs 1 --scenes box --scorers bogus
expect_refusal "unknown grasp scorer 'bogus'" --runs 1 --scenes confined_cupboard --scorers bogus
expect_refusal "unknown grasp scorer 'bogus'" --runs 1 --scenes box --scorers bogus --vertical-lift --fixed-shake
echo "physics_rate argument checks: ok"
