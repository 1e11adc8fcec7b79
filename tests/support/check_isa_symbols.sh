#!/usr/bin/env bash
# check_isa_symbols.sh LEVEL "OBJ1;OBJ2;..."
# Fails when an object compiled for instruction-set level LEVEL
# (cmake/CentristIsa.cmake) defines a global or weak symbol outside that
# level's namespace: the linker merges such symbols by name across levels,
# and could run one level's instructions on a CPU without them.
set -euo pipefail
level=$1
IFS=';' read -r -a objects <<<"$2"
status=0
for obj in "${objects[@]}"; do
  # Defined symbols of global (upper-case) or unique ('u') binding, demangled.
  while read -r kind name; do
    case $name in
      *"::$level::"* | *"::$level("* ) ;;  # in the level's namespace
      DW.ref.__gxx_personality_v0) ;;       # a pointer to the C++ unwinder, no code
      # Type descriptions are data, identical in every level: clang's
      # -fsanitize=function emits one per function type it checks calls to.
      "typeinfo for "* | "typeinfo name for "*) ;;
      *)
        echo "$obj: $kind $name is outside namespace $level"
        status=1
        ;;
    esac
  done < <(nm -C --defined-only "$obj" | awk '$2 ~ /^[A-Zu]$/ { kind = $2; $1 = ""; $2 = ""; sub(/^  */, ""); print kind, $0 }')
done
exit $status
