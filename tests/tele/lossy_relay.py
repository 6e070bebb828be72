#!/usr/bin/python3
"""A UDP relay on the loopback that loses and delays datagrams, for the
tele-palpation figures (docs/tele.md) where the kernel has no netem.

    lossy_relay.py LISTEN_PORT TARGET_PORT LOSS DELAY_MS SECONDS [SEED]

Datagrams to 127.0.0.1:LISTEN_PORT go to 127.0.0.1:TARGET_PORT and the
answers back to the sender, each direction losing the fraction LOSS
(independently, seeded) and delayed by DELAY_MS. Only 127.0.0.1 is ever
addressed; it stops by itself after SECONDS and prints what it did."""
import heapq, random, select, socket, sys, time

def main():
    lport, tport = int(sys.argv[1]), int(sys.argv[2])
    loss, delay = float(sys.argv[3]), float(sys.argv[4]) / 1000.0
    end = time.monotonic() + float(sys.argv[5])
    rnd = random.Random(int(sys.argv[6]) if len(sys.argv) > 6 else 1)
    front = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    front.bind(("127.0.0.1", lport))
    back = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    back.bind(("127.0.0.1", 0))
    target = ("127.0.0.1", tport)
    client = None
    queue = []  # (due, n, socket, data, address)
    n = passed = dropped = 0
    while time.monotonic() < end:
        now = time.monotonic()
        while queue and queue[0][0] <= now:
            _, _, sock, data, addr = heapq.heappop(queue)
            sock.sendto(data, addr)
        wait = min(0.05, max(0.0, (queue[0][0] - now) if queue else 0.05))
        ready, _, _ = select.select([front, back], [], [], wait)
        for s in ready:
            data, addr = s.recvfrom(65536)
            if addr[0] != "127.0.0.1":
                continue
            if s is front:
                client = addr
                out, dest = back, target
            else:
                if client is None:
                    continue
                out, dest = front, client
            if rnd.random() < loss:
                dropped += 1
                continue
            passed += 1
            n += 1
            heapq.heappush(queue, (time.monotonic() + delay, n, out, data, dest))
    print("relay: %d datagrams passed, %d dropped (%.2f%%)"
          % (passed, dropped, 100.0 * dropped / max(1, passed + dropped)))

main()
