# A GitHub Actions workflow for handloop: copy to .github/workflows/regression.yml.
# On every push and pull request: the tests (the README's test command), the suite in
# 4 shards merged and compared with the committed baseline (the markdown goes to the
# job summary; `gh pr comment --body-file out/compare.md` would post it on the pull
# request), and on pull requests the tracker time of the change against its base
# branch, both builds measured in one job.
name: regression
on:
  push:
  pull_request:

jobs:
  tests:
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - run: apt-get update && apt-get install -y git
      - uses: actions/checkout@v4
      - run: bash ci/test.sh

  suite:
    runs-on: ubuntu-latest
    container: debian:12
    strategy:
      fail-fast: false
      matrix:
        shard: [1, 2, 3, 4]
    steps:
      - run: apt-get update && apt-get install -y git
      - uses: actions/checkout@v4
      # Exit 1 (a verdict not as expected) is judged after the merge.
      - run: HANDLOOP_SHARD=${{ matrix.shard }}/4 bash ci/regression.sh out/shard || [ $? -eq 1 ]
      - uses: actions/upload-artifact@v4
        with:
          name: shard-${{ matrix.shard }}
          path: out/shard

  merge:
    needs: suite
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - run: apt-get update && apt-get install -y git
      - uses: actions/checkout@v4
      - uses: actions/download-artifact@v4
        with:
          path: out/shards
      - run: bash ci/setup.sh && bash ci/build.sh
      - name: merge and compare with the baseline
        run: |
          merged=0 compared=0
          ./build/tools/handloop merge out/shards/shard-* --report out/merged || merged=$?
          ./build/tools/handloop compare scenarios/baselines/report.json out/merged \
            --markdown out/compare.md || compared=$?
          cat out/compare.md >> "$GITHUB_STEP_SUMMARY"
          exit $(( merged > compared ? merged : compared ))
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: report
          path: out/merged

  latency:
    if: github.event_name == 'pull_request'
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - run: apt-get update && apt-get install -y git
      - uses: actions/checkout@v4
        with:
          fetch-depth: 0
      - run: git config --global --add safe.directory "$GITHUB_WORKSPACE"
      - run: bash ci/setup.sh
      - name: tracker time against the base branch, both measured here
        run: |
          status=0
          bash ci/examples/latency_compare.sh "origin/${{ github.base_ref }}" 2 out/latency \
            || status=$?
          cat out/latency/compare.md >> "$GITHUB_STEP_SUMMARY"
          exit $status
