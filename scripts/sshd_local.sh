#!/usr/bin/env bash
# An ssh server on 127.0.0.1:22222 for this machine's own user, keys and configuration under
# STATE_DIR (Debian's openssh-server; a machine's own sshd is not touched), so that GNU parallel
# can use this machine as an ssh login as it would a cluster's hosts (docs/sweeps.md).
#   scripts/sshd_local.sh start STATE_DIR   # prints the sshlogin: ssh -F STATE_DIR/ssh_config local
#   scripts/sshd_local.sh stop STATE_DIR    # ends the server it started, by its pid file
set -euo pipefail
command=${1:?usage: sshd_local.sh start|stop STATE_DIR}
state=${2:?usage: sshd_local.sh start|stop STATE_DIR}
mkdir -p "$state"
state=$(cd "$state" && pwd)
port=22222
case "$command" in
  start)
    [[ -x /usr/sbin/sshd ]] || { echo "sshd_local.sh: /usr/sbin/sshd not found (Debian package openssh-server)" >&2; exit 1; }
    mkdir -p /run/sshd 2>/dev/null || true
    chmod 700 "$state"
    [[ -f $state/host_key ]] || ssh-keygen -q -t ed25519 -N '' -f "$state/host_key"
    [[ -f $state/user_key ]] || ssh-keygen -q -t ed25519 -N '' -f "$state/user_key"
    cp "$state/user_key.pub" "$state/authorized_keys"
    chmod 600 "$state/authorized_keys"
    cat > "$state/sshd_config" <<CONF
Port $port
ListenAddress 127.0.0.1
HostKey $state/host_key
PidFile $state/sshd.pid
AuthorizedKeysFile $state/authorized_keys
PasswordAuthentication no
KbdInteractiveAuthentication no
PermitRootLogin prohibit-password
StrictModes no
UsePAM no
CONF
    cat > "$state/ssh_config" <<CONF
Host local
  HostName 127.0.0.1
  Port $port
  User $(id -un)
  IdentityFile $state/user_key
  IdentitiesOnly yes
  UserKnownHostsFile $state/known_hosts
  StrictHostKeyChecking accept-new
  BatchMode yes
CONF
    /usr/sbin/sshd -f "$state/sshd_config"
    for _ in $(seq 50); do
      if ssh -F "$state/ssh_config" local true 2>/dev/null; then
        echo "ssh -F $state/ssh_config local"
        exit 0
      fi
      sleep 0.1
    done
    echo "sshd_local.sh: cannot log in to 127.0.0.1:$port" >&2
    exit 1
    ;;
  stop)
    if [[ -f $state/sshd.pid ]]; then
      pid=$(cat "$state/sshd.pid")
      kill "$pid" 2>/dev/null || true
      rm -f "$state/sshd.pid"
    fi
    ;;
  *) echo "usage: sshd_local.sh start|stop STATE_DIR" >&2; exit 2 ;;
esac
