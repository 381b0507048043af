# Sourced by the test scripts that skip where a tool is missing:
# `skip REASON` exits 77 (CTest's "skipped"), except where
# COTRANSPORT_REQUIRE_ALL_TESTS is set to anything but "" or "0" (as .ci/run
# sets it): then it fails, exit 1, so that CI never passes a test it skipped.
skip() {
  if [[ -n "${COTRANSPORT_REQUIRE_ALL_TESTS:-}" && "${COTRANSPORT_REQUIRE_ALL_TESTS}" != 0 ]]; then
    echo "FAIL: $1 (COTRANSPORT_REQUIRE_ALL_TESTS is set, so this test may not skip)" >&2
    exit 1
  fi
  echo "SKIP: $1"
  exit 77
}
