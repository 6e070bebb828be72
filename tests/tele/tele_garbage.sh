#!/bin/bash
# Garbage to the station's port on the loopback: random UDP datagrams (SRT
# drops them without a word: the station must simply stay up), a datagram
# shaped as an SRT handshake but invalid (a clear line), and an SRT
# connection whose data is not the bedside's stream (a clear line, the
# connection dropped). Then a real bedside is palpated.
. "$(dirname "$0")/lib.sh"
port=$(free_port)
video=$work/skin.mp4
make_video "$video" 30
export SKINROUGH_SRT_PASSPHRASE="garbage test passphrase"
spawn 120 "$work/station.txt" "$STATION" --headless --log "$work/haptic.csv" "$port"
station=$spawned
wait_for "$work/station.txt" "listening on port $port" 20 || fail "the station did not listen"

$PY - "$port" <<'PYEOF'
import random, socket, struct, sys
port = int(sys.argv[1])
rnd = random.Random(7)                    # the same garbage every run
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
for n in range(200):                      # random datagrams, 1 to 1500 bytes
    s.sendto(bytes(rnd.randrange(256) for _ in range(1 + (n * 37) % 1500)), ("127.0.0.1", port))
# control bit set, type 0 (handshake), then a handshake body of garbage;
# libsrt calls most such bodies a rogue handshake (16 of these 20)
for n in range(20):
    s.sendto(struct.pack(">IIII", 0x80000000, 0, 0, 0) +
             bytes(rnd.randrange(256) for _ in range(48)), ("127.0.0.1", port))
PYEOF
check "an invalid handshake gets a clear line" \
  wait_for "$work/station.txt" "looked like an SRT handshake but is not a valid one" 10
check "the station is alive after the datagrams" alive "$station"

# a real SRT connection (right passphrase) carrying random bytes
spawn 20 "$work/rogue.txt" gst-launch-1.0 filesrc location=/dev/urandom blocksize=1316 \
  num-buffers=3000 ! identity sleep-time=1000 ! srtsink uri="srt://127.0.0.1:$port" mode=caller \
  passphrase="$SKINROUGH_SRT_PASSPHRASE" pbkeylen=32 auto-reconnect=false sync=false
rogue=$spawned
check "data that is not the bedside's stream gets a clear line" \
  wait_for "$work/station.txt" "came over SRT on port $port but no video frame: the data is not the bedside.s H.264" 20
kill -KILL "$rogue" 2>/dev/null; wait "$rogue" 2>/dev/null
check "the station is alive after the rogue connection" alive "$station"
check "no frame came of it" bash -c "! grep -q 'receiving .* video' '$work/station.txt'"

spawn 60 "$work/bedside.txt" "$BEDSIDE" --file "$video" "127.0.0.1:$port"
b=$spawned
check "a real bedside is palpated afterwards" \
  wait_for "$work/station.txt" "receiving 320x240 video; palpating" 40
sleep 3
kill -INT "$b"; wait "$b"
kill -INT "$station"; wait "$station"; rc=$?
check "Ctrl-C on the station exits 0 (rc $rc)" [ "$rc" -eq 0 ]
n=$(nonzero_force "$work/haptic.csv")
check "nonzero force in the haptic log ($n ticks)" [ "$n" -gt 0 ]
[ "$failures" -eq 0 ] || { echo "--- station"; cat "$work/station.txt"; echo "--- bedside"; cat "$work/bedside.txt"; }
finish
