# GitLab CI: `parallel:` runs the shard job 4 times; `--shard auto` takes
# K = CI_NODE_INDEX - 1 and N = CI_NODE_TOTAL. The merge job gets every shard's artifacts.
stages: [shards, merge]
shard:
  stage: shards
  parallel: 4
  script:
    - cargo build --release
    - ./target/release/subsim run campaigns/nightly.yaml --shard auto --traces failed --out shards/$CI_NODE_INDEX || [ $? -eq 1 ]
  artifacts:
    paths: [shards/]
merge:
  stage: merge
  script:
    - cargo build --release
    - ./target/release/subsim merge --out out/nightly shards/*
    - ./target/release/subsim report out/nightly
  artifacts:
    paths: [out/nightly/]
