# Sourced by the scripts that run the tests crate's tools (crane-batch, run-fmu, the
# valgrind workloads): the cargo profile they are built in, release unless
# CRANE_TOOLS_PROFILE=dev (scripts/test.sh sets it: `cargo test` has built them in the
# test profile, and a release build of the fmi importer's tree would cost a cold run
# minutes for the same code). Sets tools_profile and tools_dir (target/<dir>).
tools_profile=${CRANE_TOOLS_PROFILE:-release}
case $tools_profile in
  release) tools_dir=target/release ;;
  dev) tools_dir=target/debug ;;
  *) echo "CRANE_TOOLS_PROFILE=$tools_profile: release or dev" >&2; exit 2 ;;
esac
