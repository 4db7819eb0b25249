# GitHub Actions: the nightly requirement review (examples/nightly/README.md). Runs
# examples/nightly/nightly.sh on the design files of the checked-out branch, keeps the last 7
# nights' output folders in the Actions cache as the history, and uploads the published
# report.html, report.pdf and junit.xml as the artifact `nightly-report`. The job fails only
# when nightly.sh exits non-zero: a required criterion failed (1), the input is invalid (2), a
# case diverged or could not run (3), an output could not be written (4); advisory criteria
# never fail it. Copy to .github/workflows/nightly.yml.
name: nightly review
on:
  schedule: [{cron: "0 2 * * *"}]
  workflow_dispatch:
    inputs:
      campaign: {description: "campaign file", default: "campaigns/nightly.yaml"}
      vessel: {description: "vessel data file or folder (empty: the campaign's)", default: ""}
concurrency: {group: nightly-review, cancel-in-progress: false}
jobs:
  review:
    runs-on: ubuntu-latest
    timeout-minutes: 60
    env:
      SUBSIM: target/release/subsim
      NIGHTLY_CAMPAIGN: ${{ inputs.campaign || 'campaigns/nightly.yaml' }}
      NIGHTLY_VESSEL: ${{ inputs.vessel || '' }}
      NIGHTLY_DIR: nightly
      NIGHTLY_KEEP: "7"
      NIGHTLY_PUBLISH: publish
      NIGHTLY_PDF: "yes"
    steps:
      - uses: actions/checkout@v4
      # report.pdf needs a headless Chromium: GitHub's Ubuntu images ship Google Chrome
      # (google-chrome on PATH), which subsim finds; on other images it is installed here.
      - name: A browser for report.pdf
        run: command -v google-chrome || command -v chromium || { sudo apt-get update && sudo apt-get install -y chromium; }
      - run: cargo build --release
      # The history: the newest cache whose key starts with nightly-history-.
      - uses: actions/cache/restore@v4
        with:
          path: nightly/history
          key: nightly-history-${{ github.run_id }}
          restore-keys: nightly-history-
      - name: Run the nightly review
        id: review
        run: bash examples/nightly/nightly.sh
      # Saved and uploaded whatever the review's verdict, so that a failing night is published
      # and becomes the next night's baseline.
      - uses: actions/cache/save@v4
        if: always()
        with:
          path: nightly/history
          key: nightly-history-${{ github.run_id }}
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: nightly-report
          path: publish/
          if-no-files-found: warn
