#!/usr/bin/env bash
# Table 2 of the paper: frames per second of the linear and quintic box splines in B-form
# and pp-form (NN fetches) at 512x512, and the ratio pp-form / B-form (paper: 4.1x linear,
# about 50x quintic on ML). The same measurement as Table 3 on other rows, so it is
# scripts/table3.sh with the rows of scripts/paper/table2.csv; writes
# results/table2.{md,csv,jsonl}. Takes table3.sh's options (--quick, --ct, --large, ...).
exec "$(cd "$(dirname "$0")" && pwd)/table3.sh" --table 2 "$@"
