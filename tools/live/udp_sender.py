# Replays a HAMMER CSV recording to hammer-live over UDP, one row per datagram, at its own pace.
import socket, sys, time
host, port = (sys.argv[2] if len(sys.argv) > 2 else "127.0.0.1:7000").rsplit(":", 1)
speed = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0       # 1 = as recorded (30 Hz)
rows = [l.strip() for l in open(sys.argv[1]) if l.strip() and not l.startswith("#")]
sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
sock.sendto(rows[0].encode(), (host, int(port)))                 # the header: the column layout
start = time.monotonic()
for row in rows[1:]:                                             # "time" is the first column
    time.sleep(max(0.0, start + float(row.split(",")[0]) / speed - time.monotonic()))
    sock.sendto(row.encode(), (host, int(port)))
