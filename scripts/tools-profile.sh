# Sourced by the scripts that run the tools (master/: crane-batch, run-fmu, hil-latency)
# and the tests crate's valgrind workloads: the cargo profile they are built in, release unless
# CRANE_TOOLS_PROFILE=dev (scripts/test.sh sets it: `cargo test` has built them in the
# test profile, and a release build of the fmi importer's tree would cost a cold run
# minutes for the same code). Sets tools_profile and tools_dir (target/<dir>);
# build_tools BIN... builds them.
tools_profile=${CRANE_TOOLS_PROFILE:-release}
case $tools_profile in
  release) tools_dir=target/release ;;
  dev) tools_dir=target/debug ;;
  *) echo "CRANE_TOOLS_PROFILE=$tools_profile: release or dev" >&2; exit 2 ;;
esac

# In the test profile the tools are the binaries that cargo test builds beside the tests
# crate's integration tests, under a test build's features (the dev-dependencies'
# included); `cargo build --bin` resolves features without them and rebuilt the tree
# under its own: 25-47 s of a cold run here. When cargo test has run, this is a no-op.
build_tools() {
  local bins=() bin package
  for bin in "$@"; do
    package=crane-fmu-tests
    [ -f "master/src/bin/$bin.rs" ] && package=master
    bins+=(-p "$package" --bin "$bin")
  done
  case $tools_profile in
    release) cargo build --quiet --release "${bins[@]}" ;;
    dev) cargo test --quiet --workspace --no-run ;;
  esac
}
