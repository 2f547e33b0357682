#!/usr/bin/env bash
# LCM's udpm transport needs loopback to carry multicast (224.0.0.0/4), so that all traffic
# stays on this machine: `ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo`.
# It also raises the kernel's UDP receive buffer limit (net.core.rmem_max) to 8 MB, as LCM's
# multicast set-up guide recommends, so that large messages (observation images) are not dropped.
# Idempotent. As root it sets both; otherwise it prints the exact fix.
set -euo pipefail
want_rmem=8388608
rmem=$(cat /proc/sys/net/core/rmem_max 2>/dev/null || echo 0)
if (( rmem < want_rmem )) && [[ $(id -u) -eq 0 ]]; then
  sysctl -q -w net.core.rmem_max=$want_rmem || echo "LCM: could not raise net.core.rmem_max (images may be dropped)" >&2
fi
if ip route show 224.0.0.0/4 2>/dev/null | grep -q 'dev lo'; then
  exit 0
fi
if [[ $(id -u) -ne 0 ]]; then
  echo "LCM needs a loopback multicast route. Run as root:" >&2
  echo "  ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo" >&2
  exit 1
fi
ip link set lo multicast on
ip route replace 224.0.0.0/4 dev lo
echo "LCM: loopback multicast route set (224.0.0.0/4 dev lo)"
