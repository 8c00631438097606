# Sourced by the command-line test scripts, whose first two arguments are the pcdgen binary and the
# source tree: gives `pcdgen`, `top`, a private `work` directory removed on every exit (made
# writable first, as some tests take permissions away), and fail().
pcdgen=$1
top=$2
work=$(mktemp -d)
trap 'chmod -R u+rwx "$work" 2> /dev/null; rm -rf "$work"' EXIT
fail() {
  echo "FAIL: $*"
  exit 1
}
