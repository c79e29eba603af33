#!/bin/sh
# Runs a program on two MPI ranks (mpirun refuses to run as root unless told; CI runs as root).
root=""
[ "$(id -u)" -eq 0 ] && root=--allow-run-as-root
exec mpirun $root --oversubscribe -np 2 "$@"
