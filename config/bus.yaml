# The bus contract every pbvs process applies to what it receives (lib/config/bus_config.h,
# docs/DESIGN.md "The bus is hostile"). Every process config names this file (`bus:`); a
# config without the key gets these values. Units: s, counts, bytes.

# Stamps are judged against the receiver's clock: a message sent (publish_utime, else utime)
# more than max_future_s ahead or max_age_s behind is refused and counted, and never becomes
# the reference later messages are ordered against.
time_window:
  max_future_s: 0.1   # clock offset between two hosts (0 on one; NTP on a LAN: ms) + margin
  max_age_s: 1.0      # far above the loop's delays (tens of ms), far below a stale capture's

# Every message carries auth_t (lcm_types/auth_t.lcm): HMAC-SHA256 with the run's key, whose
# file sim/launch.sh creates per run and names in $PBVS_BUS_KEY_FILE. A process without the
# key publishes unsigned messages and refuses every message it receives, saying why.
require_authentication: true

# s a channel's publisher must be silent before a second one may take over (a restarted
# process); while it is live, a second publisher is refused and reported. Longer than any
# stall the loop rides through (a process stopped for 1 s), far shorter than a restart.
stream_takeover_s: 1.5

# Upper bounds on what a message may claim, checked before anything is allocated. Joint
# counts, image sizes and feature counts are narrowed further by each process's robot,
# camera and target configs.
limits:
  max_joints: 16
  max_features: 256
  max_string_bytes: 4096

# s between two PBVS_HEALTH messages of a process (its liveness and input counters).
health_period_s: 1.0
