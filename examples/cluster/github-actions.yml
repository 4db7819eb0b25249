# GitHub Actions: a matrix job per shard, then a job that merges the shards' artifacts.
# GitHub gives a matrix job no index variable, so the shard is passed explicitly as
# `--shard ${{ matrix.shard }}/4` (keep 4 equal to the length of the matrix).
# Copy to .github/workflows/nightly.yml.
name: nightly campaign
on:
  schedule: [{cron: "0 2 * * *"}]
  workflow_dispatch:
jobs:
  shard:
    runs-on: ubuntu-latest
    strategy:
      fail-fast: false
      matrix:
        shard: [0, 1, 2, 3]
    steps:
      - uses: actions/checkout@v4
      - run: cargo build --release
      # exit 1 (a required criterion failed) still leaves a complete shard to merge
      - run: >-
          ./target/release/subsim run campaigns/nightly.yaml
          --shard ${{ matrix.shard }}/4 --traces failed --out shards/${{ matrix.shard }}
          || [ $? -eq 1 ]
      - uses: actions/upload-artifact@v4
        with:
          name: shard-${{ matrix.shard }}
          path: shards/${{ matrix.shard }}
  merge:
    needs: shard
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - run: cargo build --release
      - uses: actions/download-artifact@v4
        with:
          path: shards
          pattern: shard-*
      - run: ./target/release/subsim merge --out out/nightly shards/shard-*
      - run: ./target/release/subsim report out/nightly
      - uses: actions/upload-artifact@v4
        with:
          name: nightly
          path: out/nightly
