#!/usr/bin/env bash
# LCM's udpm transport needs loopback to carry multicast (224.0.0.0/4), so that all traffic
# stays on this machine: `ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo`.
# Idempotent. As root it sets the route; otherwise it prints the exact fix.
set -euo pipefail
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
