#!/usr/bin/python3
"""Tele-palpation over SRT: the bedside sends the dermatoscope's video, the
station runs the skinrough chain and drives the haptic device.

Run through pipelines/tele-bedside.sh and pipelines/tele-station.sh; the
design, the options and the figures are in docs/tele.md.

    tele.py bedside [--file VIDEO] [--device /dev/videoN] [--bitrate KBPS]
                    [--passphrase-file F | --insecure] HOST:PORT
    tele.py station [--headless] [--haptic sim|hid] [--log FILE]
                    [--record FILE.mp4] [--passphrase-file F | --insecure] PORT

Environment (both ends):
  SKINROUGH_SRT_PASSPHRASE   the passphrase when no --passphrase-file is given
  SKINROUGH_SRT_LATENCY      SRT receive latency in ms (default 120); the link
                             uses the larger of the two ends' values
  SKINROUGH_TELE_LATENCY_CSV (station) one row per frame that reached the
                             haptic sink: seq,capture_ns,arrive_ns,force_ns
                             (CLOCK_MONOTONIC ns: left the bedside's source,
                             reached the station's parser, reached the
                             haptic sink; -1 where the frame's stamp was not
                             read), force_t (the last in the time base of
                             the haptic log, s), force_t_err (force_t may
                             be late by up to this, s)
  SKINROUGH_TELE_LOOP=0      (bedside, --file) play the file once, then end
  SKINROUGH_TELE_SIZE=WxH    (bedside) scale the video to this size first
  SKINROUGH_TELE_FPS=N       (bedside) frame rate to send (default 30)
  SKINROUGH_TELE_LINK_TIMEOUT seconds without video after which the station
                             drops the link and listens again (default 2)
  SKINROUGH_TELE_WIRE=ts     H.264 in MPEG-TS instead of RTP (both ends)
  SKINROUGH_TELE_STAGE_QUEUES=0 (station) the chain in one thread
  SKINROUGH_TELE_REPORT=0    no status line every 5 s
"""

import os
import signal
import sys
import time

import gi

gi.require_version("Gst", "1.0")
gi.require_version("GstVideo", "1.0")
gi.require_version("Gio", "2.0")
from gi.repository import Gio, GLib, Gst, GstVideo  # noqa: E402,F401  (Gio: the caller's address)

# The user-data-unregistered SEI that carries the capture time of a frame
# (H.264 D.1.6): a UUID of our own, then ASCII "t=<ns>;n=<seq>". ASCII
# digits hold no zero byte, so the payload needs no emulation prevention.
SEI_UUID = bytes.fromhex("736b696e726f7567682d74656c653031")  # "skinrough-tele01"
SRT_KEY_BYTES = 32  # AES-256
PASS_MIN, PASS_MAX = 10, 79  # what SRT accepts


# How the H.264 access units travel in the SRT stream (docs/tele.md).
SENDER_MUX = {
    "ts": "mpegtsmux alignment=7 latency=0",
    "rtp": "rtph264pay mtu=1316 pt=96 config-interval=-1 aggregate-mode=none",
}
RECEIVER_DEMUX = {
    "ts": "tsdemux name=demux latency=0",
    "rtp": "capsfilter name=demux caps=\"application/x-rtp,media=video,clock-rate=90000,"
           "encoding-name=H264,payload=96\" ! rtph264depay",
}


WIRE_NAMES = {"ts": "in MPEG-TS", "rtp": "in RTP packets"}


# Between the stages: a short blocking queue, so that the two cores work on
# consecutive frames without a backlog (appsrc drops the oldest frame).
# SKINROUGH_TELE_STAGE_QUEUES=0 runs the chain in one thread instead.
STAGE_QUEUE = ("queue max-size-buffers=1 max-size-bytes=0 max-size-time=0"
               if os.environ.get("SKINROUGH_TELE_STAGE_QUEUES", "1") != "0" else "identity")


def wire_format():
    w = os.environ.get("SKINROUGH_TELE_WIRE", "rtp")
    if w not in SENDER_MUX:
        raise UsageError("SKINROUGH_TELE_WIRE '%s': expected rtp or ts" % w)
    return w


class UsageError(Exception):
    pass


def say(prog, text):
    sys.stderr.write("%s: %s\n" % (prog, text))
    sys.stderr.flush()


def now_ns():
    # CLOCK_MONOTONIC is one clock for every process of the machine, so a
    # bedside and a station on the same host can compare their stamps.
    return time.monotonic_ns()


# ---------------------------------------------------------------- options

def parse_args(role, argv):
    opts = {"file": None, "device": None, "bitrate": 2000,
            "passphrase_file": None, "insecure": False,
            "headless": False, "haptic": "sim", "log": None, "record": None,
            "target": None}
    with_value = {"bedside": ("--file", "--device", "--bitrate", "--passphrase-file"),
                  "station": ("--haptic", "--log", "--record", "--passphrase-file")}[role]
    flags = {"bedside": ("--insecure",),
             "station": ("--headless", "--insecure")}[role]
    i = 0
    positional = []
    while i < len(argv):
        a = argv[i]
        if a in ("-h", "--help"):
            raise UsageError(None)
        name, eq, val = a.partition("=")
        if name in with_value:
            if not eq:
                if i + 1 >= len(argv):
                    raise UsageError("%s needs a value" % name)
                i += 1
                val = argv[i]
            opts[name[2:].replace("-", "_")] = val
        elif a in flags:
            opts[a[2:]] = True
        elif a.startswith("-") and a != "-":
            raise UsageError("unknown option '%s'" % a)
        else:
            positional.append(a)
        i += 1
    if len(positional) != 1:
        raise UsageError("expected one %s, got %d arguments"
                         % ("HOST:PORT" if role == "bedside" else "PORT", len(positional)))
    if opts["passphrase_file"] is not None and opts["insecure"]:
        raise UsageError("--passphrase-file and --insecure exclude each other")
    target = positional[0]
    if role == "bedside":
        host, colon, port = target.rpartition(":")
        if not colon or not host:
            raise UsageError("'%s' is not HOST:PORT" % target)
        host = host.strip("[]")
        opts["target"] = (host, parse_port(port))
        if opts["file"] is not None and opts["device"] is not None:
            raise UsageError("--file and --device exclude each other")
        try:
            opts["bitrate"] = int(opts["bitrate"])
        except ValueError:
            raise UsageError("--bitrate '%s' is not a whole number of kbit/s" % opts["bitrate"])
        if not 50 <= opts["bitrate"] <= 100000:
            raise UsageError("--bitrate %d is outside 50..100000 kbit/s" % opts["bitrate"])
        if opts["file"] is not None and not os.access(opts["file"], os.R_OK):
            raise UsageError("cannot read the video file '%s'" % opts["file"])
    else:
        opts["target"] = parse_port(target)
        if opts["haptic"] not in ("sim", "hid"):
            raise UsageError("--haptic '%s': expected sim or hid" % opts["haptic"])
        if (not opts["headless"] and not os.environ.get("DISPLAY")
                and not os.environ.get("WAYLAND_DISPLAY")):
            raise UsageError("no display (neither DISPLAY nor WAYLAND_DISPLAY is set): "
                             "give --headless to run without a window")
        if opts["record"] is not None and not opts["record"].lower().endswith(".mp4"):
            raise UsageError("--record '%s': the recording is MP4, name it FILE.mp4" % opts["record"])
    return opts


def parse_port(text):
    try:
        port = int(text)
    except ValueError:
        raise UsageError("port '%s' is not a number" % text)
    if not 1 <= port <= 65535:
        raise UsageError("port %d is outside 1..65535" % port)
    return port


def read_passphrase(prog, opts):
    """The passphrase, or None with --insecure. Raises UsageError."""
    if opts["insecure"]:
        if os.environ.get("SKINROUGH_SRT_PASSPHRASE"):
            say(prog, "--insecure: ignoring SKINROUGH_SRT_PASSPHRASE; the video travels unencrypted")
        else:
            say(prog, "--insecure: the video travels unencrypted")
        return None
    src = None
    if opts["passphrase_file"] is not None:
        path = opts["passphrase_file"]
        try:
            with open(path, "r", encoding="utf-8") as f:
                text = f.readline().rstrip("\r\n")
            st = os.stat(path)
        except (OSError, UnicodeDecodeError) as e:
            raise UsageError("cannot read the passphrase file '%s': %s" % (path, e))
        if st.st_mode & 0o077:
            say(prog, "warning: the passphrase file '%s' is readable by other users (chmod 600 it)" % path)
        src = "the passphrase file '%s'" % path
    else:
        text = os.environ.get("SKINROUGH_SRT_PASSPHRASE")
        src = "SKINROUGH_SRT_PASSPHRASE"
        if not text:
            raise UsageError("no passphrase: give --passphrase-file F or set SKINROUGH_SRT_PASSPHRASE "
                             "(the link is encrypted with AES; --insecure sends the video in the clear)")
    if not PASS_MIN <= len(text) <= PASS_MAX:
        raise UsageError("the passphrase from %s has %d characters; SRT needs %d to %d"
                         % (src, len(text), PASS_MIN, PASS_MAX))
    return text


def srt_latency_ms():
    v = os.environ.get("SKINROUGH_SRT_LATENCY", "120")
    try:
        ms = int(v)
    except ValueError:
        raise UsageError("SKINROUGH_SRT_LATENCY '%s' is not a number of ms" % v)
    if not 0 <= ms <= 10000:
        raise UsageError("SKINROUGH_SRT_LATENCY %d is outside 0..10000 ms" % ms)
    return ms


def env_float(name, default, lo, hi):
    v = os.environ.get(name)
    if v is None or v == "":
        return default
    try:
        x = float(v)
    except ValueError:
        raise UsageError("%s '%s' is not a number" % (name, v))
    if not lo <= x <= hi:
        raise UsageError("%s %s is outside %g..%g" % (name, v, lo, hi))
    return x


def set_srt_crypto(el, passphrase):
    if passphrase is not None:
        el.set_property("passphrase", passphrase)
        el.set_property("pbkeylen", SRT_KEY_BYTES)


# ------------------------------------------------- SRT's own log, filtered

class SrtLogWatch:
    """Reads libsrt's log (through GStreamer's 'srtlib' category) for the
    handshake rejections that the SRT elements do not report themselves: a
    wrong or missing passphrase is only a 'Connection does not exist' error
    at the caller and nothing at all at the listener."""

    def __init__(self, prog, on_reject):
        self.prog = prog
        self.on_reject = on_reject
        self.last = 0.0
        Gst.debug_set_threshold_for_name("srtlib", Gst.DebugLevel.INFO)
        if not os.environ.get("GST_DEBUG"):
            Gst.debug_remove_log_function(None)
        Gst.debug_add_log_function(self._log, None)

    def _log(self, category, level, file, function, line, obj, message, *user):
        if category.get_name() != "srtlib":
            return
        text = message.get() or ""
        reason = None
        if "Incorrect passphrase" in text or "BADSECRET" in text:
            reason = "badsecret"
        elif "NOSECRET" in text or "UNSECURE" in text or "Password required or unexpected" in text:
            reason = "nosecret"
        elif "ROGUE HS" in text:
            reason = "rogue"
        elif "rsp(REJECT)" in text or "REJECT reported" in text:
            reason = "rejected"
        if reason is None:
            return
        t = time.monotonic()
        if t - self.last < 0.5:  # one handshake logs several lines
            return
        self.last = t
        GLib.idle_add(self.on_reject, reason, text.strip())


def reject_sentence(reason, peer):
    if reason == "badsecret":
        return ("the %s refused the connection: wrong passphrase (the two ends' SRT "
                "passphrases differ)" % peer)
    if reason == "nosecret":
        return ("the %s refused the connection: one end encrypts and the other does not "
                "(give both the same passphrase, or --insecure to both)" % peer)
    return "the SRT handshake with the %s was rejected" % peer


# ----------------------------------------------------------------- H.264

def find_nal_starts(data):
    """Offsets of the NAL headers (after 00 00 01) in an Annex B buffer."""
    out = []
    i = data.find(b"\x00\x00\x01")
    while i >= 0:
        out.append(i + 3)
        i = data.find(b"\x00\x00\x01", i + 3)
    return out


def sei_capture_nal(capture_ns, seq):
    text = b"t=%d;n=%d" % (capture_ns, seq)
    payload = SEI_UUID + text
    size = len(payload)
    body = bytearray([0x06, 0x05])  # SEI NAL, payload type 5
    while size >= 255:
        body.append(0xFF)
        size -= 255
    body.append(size)
    return b"\x00\x00\x00\x01" + bytes(body) + payload + b"\x80"


def insert_sei(au, sei):
    """The access unit with the SEI NAL put before its first slice."""
    for start in find_nal_starts(au):
        if start < len(au) and (au[start] & 0x1F) in (1, 5):
            cut = start - 3
            if cut > 0 and au[cut - 1] == 0:
                cut -= 1  # 4-byte start code
            return au[:cut] + sei + au[cut:]
    return au + sei


def read_capture_sei(data):
    """(capture_ns, seq) from our SEI in an access unit, or None."""
    i = data.find(SEI_UUID)
    if i < 0:
        return None
    j = i + len(SEI_UUID)
    end = data.find(b"\x80", j)
    if end < 0 or end - j > 48:
        return None
    try:
        fields = dict(kv.split(b"=", 1) for kv in data[j:end].split(b";"))
        return int(fields[b"t"]), int(fields[b"n"])
    except (ValueError, KeyError):
        return None


# --------------------------------------------------------------- bedside

class Bedside:
    """Two pipelines: the capture (source, pacing, H.264 encoder, appsink)
    runs for the whole session; the sender (appsrc, RTP or MPEG-TS, srtsink in
    caller mode) is rebuilt whenever the connection fails, every second
    until the station listens."""

    PROG = "tele-bedside"

    def __init__(self, opts, passphrase):
        self.opts = opts
        self.passphrase = passphrase
        self.host, self.port = opts["target"]
        self.latency = srt_latency_ms()
        self.fps = int(env_float("SKINROUGH_TELE_FPS", 30, 1, 120))
        self.loop_file = os.environ.get("SKINROUGH_TELE_LOOP", "1") != "0"
        self.size = os.environ.get("SKINROUGH_TELE_SIZE")
        if self.size:
            w, x, h = self.size.partition("x")
            if not (x and w.isdigit() and h.isdigit() and int(w) >= 16 and int(h) >= 16):
                raise UsageError("SKINROUGH_TELE_SIZE '%s' is not WxH" % self.size)
        self.main = GLib.MainLoop()
        self.capture = None
        self.sender = None
        self.connected = False
        self.retry_id = 0
        self.seq = 0
        self.stamps = {}  # capture PTS -> monotonic ns when the frame left the source
        self.sent_bytes = 0
        self.sent_frames = 0
        self.stat_t0 = time.monotonic()
        self.rejections = 0
        self.quitting = False
        self.exit_code = 0
        self.need_key = True
        self.warned_wait = False
        self.last_reject = None
        SrtLogWatch(self.PROG, self.on_reject)

    # capture ------------------------------------------------------------
    def source_desc(self):
        if self.opts["file"] is not None:
            loc = self.opts["file"].replace("\\", "\\\\").replace('"', '\\"')
            src = 'filesrc location="%s" ! decodebin ! videoconvert ! videorate ! clocksync' % loc
        else:
            dev = self.opts["device"] or "/dev/video0"
            src = 'v4l2src device="%s" ! decodebin ! videoconvert ! videorate' % dev
        scale = ""
        if self.size:
            w, _, h = self.size.partition("x")
            scale = " ! videoscale ! video/x-raw,width=%s,height=%s" % (w, h)
        return (src + scale + " ! video/x-raw,format=I420,framerate=%d/1" % self.fps +
                " ! identity name=stamp" +
                " ! x264enc name=enc tune=zerolatency speed-preset=ultrafast bitrate=%d"
                " key-int-max=%d bframes=0 byte-stream=true aud=false"
                " ! video/x-h264,stream-format=byte-stream,alignment=au"
                " ! appsink name=au sync=false max-buffers=4 drop=false emit-signals=true"
                % (self.opts["bitrate"], self.fps))

    def start_capture(self):
        try:
            self.capture = Gst.parse_launch(self.source_desc())
        except GLib.Error as e:
            raise UsageError("cannot build the capture pipeline: %s" % e.message)
        stamp = self.capture.get_by_name("stamp")
        stamp.get_static_pad("src").add_probe(Gst.PadProbeType.BUFFER, self.on_captured)
        self.capture.get_by_name("au").connect("new-sample", self.on_au)
        bus = self.capture.get_bus()
        bus.add_signal_watch()
        bus.connect("message", self.on_capture_msg)
        # A file loops without a gap by segment seeks: the running time (and
        # the encoder's timestamps) go on across the file's end. clocksync
        # makes the pipeline live (no preroll), so the first segment seek
        # waits for the first frame.
        self.loop_armed = not (self.opts["file"] is not None and self.loop_file)
        if self.capture.set_state(Gst.State.PLAYING) == Gst.StateChangeReturn.FAILURE:
            msg = self.capture.get_bus().pop_filtered(Gst.MessageType.ERROR)
            self.fail_capture(msg.parse_error()[0].message if msg is not None
                              else "it would not start")

    def arm_loop(self):
        if self.capture is not None and not self.quitting:
            self.capture.seek_simple(Gst.Format.TIME, Gst.SeekFlags.FLUSH | Gst.SeekFlags.SEGMENT, 0)
        return False

    def on_captured(self, pad, info):
        if not self.loop_armed:
            self.loop_armed = True
            GLib.idle_add(self.arm_loop)
        buf = info.get_buffer()
        if buf.pts != Gst.CLOCK_TIME_NONE:
            self.stamps[buf.pts] = now_ns()
            if len(self.stamps) > 256:
                for k in sorted(self.stamps)[:128]:
                    del self.stamps[k]
        return Gst.PadProbeReturn.OK

    def on_au(self, sink):
        sample = sink.emit("pull-sample")
        if sample is None:
            return Gst.FlowReturn.EOS
        buf = sample.get_buffer()
        sender = self.sender
        if sender is None or not self.connected_or_connecting():
            return Gst.FlowReturn.OK
        key = not buf.has_flags(Gst.BufferFlags.DELTA_UNIT)
        if self.need_key:
            if not key:
                return Gst.FlowReturn.OK
            self.need_key = False
        ok, info = buf.map(Gst.MapFlags.READ)
        if not ok:
            return Gst.FlowReturn.OK
        try:
            data = bytes(info.data)
        finally:
            buf.unmap(info)
        cap = self.stamps.pop(buf.pts, now_ns())
        self.seq += 1
        out = Gst.Buffer.new_wrapped(insert_sei(data, sei_capture_nal(cap, self.seq)))
        if not key:
            out.set_flags(Gst.BufferFlags.DELTA_UNIT)
        out.duration = buf.duration
        src = sender.get_by_name("src")
        if src.emit("push-buffer", out) == Gst.FlowReturn.OK:
            self.sent_bytes += out.get_size()
            self.sent_frames += 1
        return Gst.FlowReturn.OK

    def connected_or_connecting(self):
        return not self.quitting

    def on_capture_msg(self, bus, msg):
        t = msg.type
        if t == Gst.MessageType.SEGMENT_DONE:
            self.capture.seek_simple(Gst.Format.TIME, Gst.SeekFlags.SEGMENT, 0)
        elif t == Gst.MessageType.EOS:
            say(self.PROG, "the video source ended")
            self.stop(0)
        elif t == Gst.MessageType.ERROR:
            err, dbg = msg.parse_error()
            self.fail_capture("%s (%s)" % (err.message, msg.src.get_name()))

    def fail_capture(self, text):
        what = self.opts["file"] or self.opts["device"] or "/dev/video0"
        say(self.PROG, "error: the video source '%s' failed: %s" % (what, text))
        self.stop(1)

    def request_key(self):
        self.need_key = True
        if self.capture is not None:
            ev = GstVideo.video_event_new_upstream_force_key_unit(Gst.CLOCK_TIME_NONE, True, 0)
            self.capture.get_by_name("au").send_event(ev)

    # sender -------------------------------------------------------------
    def start_sender(self):
        self.retry_id = 0
        if self.quitting:
            return False
        desc = ("appsrc name=src is-live=true format=time do-timestamp=true block=false"
                " max-bytes=4000000 leaky-type=downstream"
                " caps=video/x-h264,stream-format=byte-stream,alignment=au"
                " ! h264parse config-interval=-1 ! " + SENDER_MUX[wire_format()] +
                " ! srtsink name=srt mode=caller wait-for-connection=true sync=false")
        self.sender = Gst.parse_launch(desc)
        srt = self.sender.get_by_name("srt")
        srt.set_property("uri", "srt://%s:%d" % (self.host if ":" not in self.host
                                                 else "[%s]" % self.host, self.port))
        srt.set_property("latency", self.latency)
        set_srt_crypto(srt, self.passphrase)
        bus = self.sender.get_bus()
        bus.add_signal_watch()
        bus.connect("message", self.on_sender_msg)
        self.connected = False
        self.request_key()
        if self.sender.set_state(Gst.State.PLAYING) == Gst.StateChangeReturn.FAILURE:
            self.sender_failed(None)
        return False

    def on_sender_msg(self, bus, msg):
        if msg.src is None or self.sender is None:
            return
        t = msg.type
        if t == Gst.MessageType.ERROR:
            err, dbg = msg.parse_error()
            self.sender_failed(err.message)
        elif t == Gst.MessageType.STATE_CHANGED and msg.src == self.sender:
            old, new, pending = msg.parse_state_changed()
            if new == Gst.State.PLAYING and not self.connected:
                GLib.timeout_add(300, self.check_connected)

    def check_connected(self):
        """Polled until the first frames went out on this sender."""
        if self.sender is None or self.connected:
            return False
        if self.sent_frames == 0:
            return True
        self.connected = True
        self.warned_wait = False
        say(self.PROG, "connected to the station at %s:%d (SRT latency %d ms, %s)"
            % (self.host, self.port, self.latency,
               "AES-%d" % (SRT_KEY_BYTES * 8) if self.passphrase else "unencrypted"))
        return False

    def on_reject(self, reason, text):
        self.last_reject = reason
        self.rejections += 1
        if self.rejections == 1 or self.rejections % 30 == 0:
            say(self.PROG, "error: " + reject_sentence(reason, "station") +
                "; retrying every second")
        return False

    def sender_failed(self, text):
        old = self.sender
        self.sender = None
        if old is not None:
            old.get_bus().remove_signal_watch()
            old.set_state(Gst.State.NULL)
        if self.quitting:
            return
        if self.connected:
            say(self.PROG, "warning: the link to the station was lost (%s); reconnecting" % text)
        elif not self.warned_wait and self.last_reject is None:
            say(self.PROG, "waiting for the station at %s:%d to listen (retrying every second)"
                % (self.host, self.port))
            self.warned_wait = True
        self.connected = False
        self.last_reject = None
        if self.retry_id == 0:
            self.retry_id = GLib.timeout_add(1000, self.start_sender)

    def report(self):
        dt = time.monotonic() - self.stat_t0
        if dt > 0 and self.sent_frames:
            say(self.PROG, "sent %d frames, %.0f kbit/s" % (self.sent_frames,
                                                          self.sent_bytes * 8 / dt / 1000))
        self.sent_frames = 0
        self.sent_bytes = 0
        self.stat_t0 = time.monotonic()
        return True

    def stop(self, code):
        if self.quitting:
            return False
        self.quitting = True
        self.exit_code = max(self.exit_code, code)
        if self.retry_id:
            GLib.source_remove(self.retry_id)
            self.retry_id = 0
        for p in (self.sender, self.capture):
            if p is not None:
                p.set_state(Gst.State.NULL)
        self.main.quit()
        return False

    def run(self):
        say(self.PROG, "sending %s to %s:%d, %d kbit/s H.264, %s" % (
            self.opts["file"] or self.opts["device"] or "/dev/video0",
            self.host, self.port, self.opts["bitrate"],
            "AES-%d encrypted" % (SRT_KEY_BYTES * 8) if self.passphrase else "unencrypted"))
        self.start_capture()
        if not self.quitting:
            self.start_sender()
        for sig in (signal.SIGINT, signal.SIGTERM):
            GLib.unix_signal_add(GLib.PRIORITY_HIGH, sig, self.on_signal)
        if os.environ.get("SKINROUGH_TELE_REPORT", "1") != "0":
            GLib.timeout_add_seconds(5, self.report)
        if not self.quitting:
            self.main.run()
        return self.exit_code

    def on_signal(self):
        say(self.PROG, "stopping")
        self.stop(0)
        return False


# --------------------------------------------------------------- station

def quantile(sorted_values, q):
    if not sorted_values:
        return float("nan")
    pos = q * (len(sorted_values) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(sorted_values) - 1)
    return sorted_values[lo] + (sorted_values[hi] - sorted_values[lo]) * (pos - lo)


class Station:
    """Two pipelines: the receiver (srtsrc listener, RTP or MPEG-TS, H.264 decoder,
    appsink) is rebuilt for every bedside connection; the processing
    pipeline (appsrc, the skinrough chain, hapticsink, display, recording)
    lives for the whole session, so the haptic sink, the window and the MP4
    see one continuous stream with gaps where the link was down."""

    PROG = "tele-station"

    def __init__(self, opts, passphrase):
        self.opts = opts
        self.passphrase = passphrase
        self.port = opts["target"]
        self.latency = srt_latency_ms()
        self.link_timeout = env_float("SKINROUGH_TELE_LINK_TIMEOUT", 2.0, 0.3, 60)
        self.main = GLib.MainLoop()
        self.receiver = None
        self.proc = None
        self.appsrc = None
        self.caps = None
        self.size = None
        self.quitting = False
        self.exit_code = 0
        self.state = "listening"  # listening, streaming, stalled
        self.last_frame = 0.0
        self.restart_id = 0
        self.au_stamps = {}    # receiver PTS -> (capture_ns, seq, arrive_ns)
        self.proc_stamps = {}  # processing PTS -> (capture_ns, seq, arrive_ns)
        self.latencies = []    # capture to force, ms, since the last report
        self.all_latencies = []
        self.total_frames = 0
        self.total_bytes = 0
        self.srt_lost = 0      # SRT packets lost and not recovered in time, all links
        self.srt_rtt = 0
        self.conn_srt = [0, 0]     # last counters seen on this connection
        self.rtp_next = None       # next RTP sequence number expected
        self.rtp_missing = 0       # RTP packets that never came: SRT gave up
        self.frames = 0
        self.bytes = 0
        self.stat_t0 = time.monotonic()
        self.rejections = 0
        self.last_reject = None
        self.bad_input = 0
        self.conn_bytes = 0     # bytes on this connection
        self.conn_first = 0.0   # when its first bytes came
        self.conn_frames = 0    # frames decoded from it
        self.lat_csv = None
        path = os.environ.get("SKINROUGH_TELE_LATENCY_CSV")
        if path:
            self.lat_csv = open(path, "w", buffering=1)
            self.lat_csv.write("seq,capture_ns,arrive_ns,force_ns,force_t,force_t_err\n")
        SrtLogWatch(self.PROG, self.on_reject)

    # receiver -----------------------------------------------------------
    def receiver_desc(self):
        # Every later bedside is scaled to the size of the first, which the
        # processing pipeline (and a recording) keeps for the session.
        scale = ""
        if self.size is not None:
            scale = (" ! videoscale ! video/x-raw,format=I420,width=%d,height=%d,"
                     "pixel-aspect-ratio=1/1" % self.size)
        else:
            scale = " ! video/x-raw,format=I420"
        return ("srtsrc name=srt mode=listener wait-for-connection=true keep-listening=false"
                " ! " + RECEIVER_DEMUX[wire_format()] +
                " ! h264parse name=parse ! avdec_h264 name=dec"
                " ! videoconvert" + scale +
                " ! appsink name=frames sync=false max-buffers=2 drop=true emit-signals=true")

    def start_receiver(self):
        self.restart_id = 0
        if self.quitting:
            return False
        self.receiver = Gst.parse_launch(self.receiver_desc())
        srt = self.receiver.get_by_name("srt")
        srt.set_property("uri", "srt://:%d" % self.port)
        srt.set_property("latency", self.latency)
        set_srt_crypto(srt, self.passphrase)
        try:
            srt.connect("caller-added", self.on_caller_added)
        except TypeError:
            pass
        srt.get_static_pad("src").add_probe(Gst.PadProbeType.BUFFER, self.on_ts_bytes)
        self.receiver.get_by_name("parse").get_static_pad("sink").add_probe(
            Gst.PadProbeType.BUFFER, self.on_au)
        self.receiver.get_by_name("frames").connect("new-sample", self.on_frame)
        bus = self.receiver.get_bus()
        bus.add_signal_watch()
        bus.connect("message", self.on_receiver_msg)
        self.au_stamps.clear()
        self.conn_bytes = 0
        self.conn_frames = 0
        self.rtp_next = None
        self.rtp_wire = wire_format() == "rtp"
        if self.receiver.set_state(Gst.State.PLAYING) == Gst.StateChangeReturn.FAILURE:
            say(self.PROG, "error: cannot listen on port %d (is it in use?)" % self.port)
            self.stop(1)
        elif not self.announced:
            # the socket is bound once srtsrc has started
            self.announced = True
            say(self.PROG, "listening on port %d (SRT latency %d ms, %s), haptic device %s"
                % (self.port, self.latency,
                   "AES-%d" % (SRT_KEY_BYTES * 8) if self.passphrase else "unencrypted",
                   self.opts["haptic"]))
        return False

    def on_caller_added(self, el, sock, addr):
        try:
            who = "%s:%d" % (addr.get_address().to_string(), addr.get_port())
        except AttributeError:
            who = "an unknown address"
        GLib.idle_add(self.say_connected, who)

    def say_connected(self, who):
        say(self.PROG, "bedside connected from %s" % who)
        return False

    def on_ts_bytes(self, pad, info):
        buf = info.get_buffer()
        n = buf.get_size()
        if self.rtp_wire and n >= 12:
            # One RTP packet per SRT message: a sequence gap is a packet
            # that SRT did not recover within its latency.
            head = buf.extract_dup(0, 4)
            seq = (head[2] << 8) | head[3]
            if self.rtp_next is not None and seq != self.rtp_next:
                gap = (seq - self.rtp_next) & 0xFFFF
                if gap < 1000:
                    self.rtp_missing += gap
            self.rtp_next = (seq + 1) & 0xFFFF
        self.bytes += n
        self.total_bytes += n
        if self.conn_bytes == 0:
            self.conn_first = time.monotonic()
        self.conn_bytes += n
        return Gst.PadProbeReturn.OK

    def on_au(self, pad, info):
        buf = info.get_buffer()
        ok, m = buf.map(Gst.MapFlags.READ)
        if ok:
            try:
                stamp = read_capture_sei(bytes(m.data))
            finally:
                buf.unmap(m)
            if stamp is not None and buf.pts != Gst.CLOCK_TIME_NONE:
                self.au_stamps[buf.pts] = (stamp[0], stamp[1], now_ns())
                if len(self.au_stamps) > 256:
                    for k in sorted(self.au_stamps)[:128]:
                        del self.au_stamps[k]
        return Gst.PadProbeReturn.OK

    def on_frame(self, sink):
        """On the receiver's streaming thread: hand the frame straight to
        the processing pipeline (appsrc is thread-safe). Going through the
        main loop instead would let frames queue up behind Python work."""
        sample = sink.emit("pull-sample")
        if sample is None:
            return Gst.FlowReturn.EOS
        buf = sample.get_buffer()
        stamp = self.au_stamps.pop(buf.pts, None)
        self.last_frame = time.monotonic()
        self.conn_frames += 1
        if self.state != "streaming" and not self.state_pending:
            self.state_pending = True
            GLib.idle_add(self.mark_streaming, sample.get_caps())
        appsrc = self.appsrc
        proc = self.proc
        if appsrc is None or proc is None or self.quitting:
            return Gst.FlowReturn.OK
        clock = proc.get_clock()
        if clock is None:
            return Gst.FlowReturn.OK
        out = buf.copy_deep()
        pts = clock.get_time() - proc.get_base_time()
        out.pts = pts
        out.dts = Gst.CLOCK_TIME_NONE
        out.duration = Gst.CLOCK_TIME_NONE
        # every frame is noted, with (-1, -1, -1) when its SEI was not read,
        # so that the CSV lists every frame that reached the haptic sink
        self.proc_stamps[pts] = stamp if stamp is not None else (-1, -1, -1)
        if len(self.proc_stamps) > 256:
            for k in sorted(self.proc_stamps)[:128]:
                self.proc_stamps.pop(k, None)
        self.frames += 1
        self.total_frames += 1
        appsrc.emit("push-buffer", out)
        return Gst.FlowReturn.OK

    def mark_streaming(self, caps):
        """Main loop: the first frame of a connection (or after a stall)."""
        self.state_pending = False
        if self.quitting:
            return False
        if self.state != "streaming":
            if self.state == "stalled" or (self.state == "listening" and self.proc is not None):
                say(self.PROG, "video from the bedside again; palpation resumes")
            self.state = "streaming"
        if self.proc is None:
            s = caps.get_structure(0)
            self.size = (s.get_value("width"), s.get_value("height"))
            self.start_processing()
            say(self.PROG, "receiving %dx%d video; palpating" % self.size)
        return False

    def on_receiver_msg(self, bus, msg):
        if self.receiver is None or msg.src is None:
            return
        t = msg.type
        if t == Gst.MessageType.EOS:
            self.link_lost("the bedside closed the connection")
        elif t == Gst.MessageType.ERROR:
            err, dbg = msg.parse_error()
            name = msg.src.get_name()
            if name in ("demux", "parse", "dec") or "typefind" in name:
                self.bad_input += 1
                say(self.PROG, "error: the data on port %d is not the bedside's H.264 (%s: %s); "
                    "dropping the connection" % (self.port, name, err.message))
                self.conn_bytes = 0
                self.link_lost(None)
            else:
                self.link_lost("%s: %s" % (name, err.message))

    def on_reject(self, reason, text):
        self.rejections += 1
        if reason != self.last_reject or self.rejections % 30 == 0:
            if reason == "rogue":
                say(self.PROG, "error: a datagram on port %d looked like an SRT handshake but is "
                    "not a valid one; ignored it, still listening" % self.port)
            else:
                say(self.PROG, "error: a bedside tried to connect and was refused: " +
                    {"badsecret": "wrong passphrase (the two ends' SRT passphrases differ)",
                     "nosecret": "one end encrypts and the other does not",
                     }.get(reason, "the SRT handshake was rejected") +
                    "; still listening on port %d" % self.port)
        self.last_reject = reason
        return False

    def srt_counts(self, receiver):
        """(lost, rtt_ms) of the receiver's link: the packets SRT saw missing
        (recovered or not) and the round trip. A listener's statistics hold
        one structure per caller in 'callers'."""
        st = receiver.get_by_name("srt").get_property("stats") if receiver else None
        if st is None:
            return [0, 0]
        parts = [st]
        if st.has_field("callers"):
            callers = st.get_value("callers")
            parts = list(callers) if callers is not None else []
        out = [0, 0]
        for part in parts:
            if isinstance(part, Gst.Structure):
                if part.has_field("packets-received-lost"):
                    out[0] += int(part.get_value("packets-received-lost"))
                if part.has_field("rtt-ms"):
                    out[1] = max(out[1], int(round(part.get_value("rtt-ms"))))
        return out

    def sample_srt_counts(self):
        # The counters vanish with the caller's socket: keep the last seen.
        if self.receiver is not None:
            c = self.srt_counts(self.receiver)
            if c[0] >= self.conn_srt[0]:
                self.conn_srt = c

    def close_srt_counts(self):
        self.srt_lost += self.conn_srt[0]
        self.srt_rtt = max(self.srt_rtt, self.conn_srt[1])
        self.conn_srt = [0, 0]

    def link_lost(self, why):
        old = self.receiver
        self.receiver = None
        if old is not None:
            self.close_srt_counts()
        if old is not None and not self.quitting:
            self.report_bad_data()
        if old is not None:
            old.get_bus().remove_signal_watch()
            old.set_state(Gst.State.NULL)
        if self.quitting:
            return
        if why is not None and self.state in ("streaming", "stalled"):
            say(self.PROG, "warning: link to the bedside lost (%s); force is zero; listening again "
                "on port %d" % (why, self.port))
        self.state = "listening"
        if self.restart_id == 0:
            self.restart_id = GLib.timeout_add(100, self.start_receiver)

    def watch_link(self):
        if self.quitting:
            return False
        self.ticks_seen = getattr(self, "ticks_seen", 0) + 1
        if self.ticks_seen % 5 == 0:
            self.sample_srt_counts()
        if self.state in ("streaming", "stalled"):
            quiet = time.monotonic() - self.last_frame
            if self.state == "streaming" and quiet > 0.5:
                self.state = "stalled"
                say(self.PROG, "warning: no video from the bedside for %.1f s; force ramps to zero "
                    "(haptic watchdog %d ms)" % (quiet, self.watchdog_ms))
            if quiet > self.link_timeout:
                self.link_lost("no video for %.1f s" % quiet)
        elif (self.receiver is not None and self.conn_bytes > 0 and self.conn_frames == 0
              and time.monotonic() - self.conn_first > max(self.link_timeout, 1.0)):
            self.link_lost(None)
        return True

    def report_bad_data(self):
        """A connection that brought bytes but not one frame."""
        if self.conn_bytes > 0 and self.conn_frames == 0:
            self.bad_input += 1
            say(self.PROG, "error: %d bytes came over SRT on port %d but no video frame: the data "
                "is not the bedside's H.264 (%s); dropped the connection, listening again"
                % (self.conn_bytes, self.port, WIRE_NAMES[wire_format()]))
        self.conn_bytes = 0

    # processing ---------------------------------------------------------
    def start_processing(self):
        w, h = self.size
        # Set explicitly, whatever the element's defaults: no clock sync (a
        # frame is palpated the moment it is ready), the 100 ms watchdog and
        # the 20 ms ramp to zero force that docs/tele.md promises.
        haptic = ("hapticsink name=haptic device=%s sync=false watchdog=%d ramp-time=%d"
                  % (self.opts["haptic"], self.watchdog_ms, self.ramp_ms))
        branches = [("queue leaky=downstream max-size-buffers=2 max-size-bytes=0 max-size-time=0 ! "
                     + haptic)]
        if not self.opts["headless"]:
            branches.append("queue leaky=downstream max-size-buffers=2 max-size-bytes=0 "
                            "max-size-time=0 ! videoconvert ! autovideosink sync=false")
        if self.opts["record"] is not None:
            branches.append("queue max-size-buffers=60 max-size-bytes=0 max-size-time=0 ! "
                            "videoconvert ! video/x-raw,format=I420 ! "
                            "x264enc tune=zerolatency speed-preset=ultrafast key-int-max=30 ! "
                            "h264parse ! mp4mux name=mux ! filesink name=rec")
        desc = ("appsrc name=src is-live=true format=time do-timestamp=false block=false"
                " max-bytes=0 max-buffers=2 leaky-type=downstream"
                " caps=video/x-raw,format=I420,width=%d,height=%d,framerate=0/1"
                " ! skinstretch ! %s ! bilateral ! %s ! sobelgrad ! %s ! sfgblend ! %s"
                " ! roughness name=rough"
                " ! tee name=t" % ((w, h) + (STAGE_QUEUE,) * 4))
        for b in branches:
            desc += " t. ! " + b
        self.proc = Gst.parse_launch(desc)
        hs = self.proc.get_by_name("haptic")
        if self.opts["log"] is not None:
            hs.set_property("log-file", self.opts["log"])
        hs.get_static_pad("sink").add_probe(Gst.PadProbeType.BUFFER, self.on_force)
        rough = self.proc.get_by_name("rough")
        rough.set_property("message", False)
        if self.opts["record"] is not None:
            self.proc.get_by_name("rec").set_property("location", self.opts["record"])
        self.appsrc = self.proc.get_by_name("src")
        bus = self.proc.get_bus()
        bus.add_signal_watch()
        bus.connect("message", self.on_proc_msg)
        # hapticsink's log counts seconds from the start of its servo, on
        # READY -> PAUSED: bracket that moment by taking the sink to PAUSED
        # alone (from READY), so the latency CSV's force_t is in the log's
        # time base, late by at most the bracket.
        ok = hs.set_state(Gst.State.READY) != Gst.StateChangeReturn.FAILURE
        t_a = now_ns()
        ok = ok and hs.set_state(Gst.State.PAUSED) != Gst.StateChangeReturn.FAILURE
        t_b = now_ns()
        self.haptic_t0 = t_a
        self.haptic_t0_err = t_b - t_a
        if not ok or self.proc.set_state(Gst.State.PLAYING) == Gst.StateChangeReturn.FAILURE:
            say(self.PROG, "error: the processing pipeline would not start (haptic device '%s'?)"
                % self.opts["haptic"])
            self.stop(1)

    def on_force(self, pad, info):
        buf = info.get_buffer()
        stamp = self.proc_stamps.pop(buf.pts, None)
        if stamp is not None:
            t = now_ns()
            if stamp[0] >= 0:
                self.latencies.append((t - stamp[0]) / 1e6)
                self.all_latencies.append((t - stamp[0]) / 1e6)
            if self.lat_csv is not None:
                self.lat_csv.write("%d,%d,%d,%d,%.6f,%.6f\n" % (
                    stamp[1], stamp[0], stamp[2], t, (t - self.haptic_t0) * 1e-9,
                    self.haptic_t0_err * 1e-9))
        return Gst.PadProbeReturn.OK

    def on_proc_msg(self, bus, msg):
        t = msg.type
        if t == Gst.MessageType.ERROR:
            err, dbg = msg.parse_error()
            say(self.PROG, "error: %s: %s" % (msg.src.get_name(), err.message))
            self.stop(1)
        elif t == Gst.MessageType.WARNING:
            err, dbg = msg.parse_warning()
            say(self.PROG, "warning: %s: %s" % (msg.src.get_name(), err.message))
        elif t == Gst.MessageType.EOS and self.eos_wait:
            self.finish()

    def report(self):
        if self.quitting:
            return False
        dt = time.monotonic() - self.stat_t0
        if self.frames and dt > 0:
            lat = sorted(self.latencies)
            line = "%.1f fps, %.0f kbit/s" % (self.frames / dt, self.bytes * 8 / dt / 1000)
            if lat:
                line += ", capture to force %.0f ms median, %.0f ms p95" % (
                    quantile(lat, 0.5), quantile(lat, 0.95))
            if self.receiver is not None:
                lost, rtt = self.srt_counts(self.receiver)
                line += ", SRT lost %d packets, RTT %d ms" % (lost, rtt)
            say(self.PROG, line)
        self.frames = 0
        self.bytes = 0
        self.latencies = []
        self.stat_t0 = time.monotonic()
        return True

    # life ---------------------------------------------------------------
    watchdog_ms = 100
    ramp_ms = 20
    state_pending = False
    rtp_wire = False
    announced = False
    eos_wait = False
    haptic_t0 = 0
    haptic_t0_err = 0

    def stop(self, code):
        """Ends the session: the receiver at once, then EOS through the
        processing pipeline so that the MP4 gets its index."""
        if self.quitting:
            return False
        self.quitting = True
        self.exit_code = max(self.exit_code, code)
        if self.receiver is not None:
            self.sample_srt_counts()
            self.close_srt_counts()
            self.receiver.get_bus().remove_signal_watch()
            self.receiver.set_state(Gst.State.NULL)
            self.receiver = None
        self.summary()
        if self.proc is not None and code == 0:
            self.eos_wait = True
            self.appsrc.emit("end-of-stream")
            GLib.timeout_add_seconds(10, self.finish_late)
        else:
            self.finish()
        return False

    def finish_late(self):
        if self.eos_wait:
            say(self.PROG, "warning: the pipeline did not drain in 10 s; the recording may be cut")
            self.finish()
        return False

    def summary(self):
        lat = sorted(self.all_latencies)
        dt = time.monotonic() - self.t_start
        line = "session: %d frames, %.0f kbit/s received" % (
            self.total_frames, self.total_bytes * 8 / dt / 1000 if dt > 0 else 0)
        if lat:
            line += ", capture to force %.1f ms median, %.1f ms p95 (%d frames)" % (
                quantile(lat, 0.5), quantile(lat, 0.95), len(lat))
        line += ", SRT packets lost %d (recovered or not), RTT %d ms" % (
            self.srt_lost, self.srt_rtt)
        if wire_format() == "rtp":
            line += ", RTP packets missing after SRT %d" % self.rtp_missing
        say(self.PROG, line)

    def finish(self):
        self.eos_wait = False
        if self.proc is not None:
            self.proc.set_state(Gst.State.NULL)
            self.proc = None
        if self.lat_csv is not None:
            self.lat_csv.close()
            self.lat_csv = None
        if self.opts["record"] is not None and self.size is not None:
            say(self.PROG, "recording written to %s" % self.opts["record"])
        self.main.quit()

    def on_signal(self):
        say(self.PROG, "stopping")
        self.stop(0)
        return False

    def run(self):
        for sig in (signal.SIGINT, signal.SIGTERM):
            GLib.unix_signal_add(GLib.PRIORITY_HIGH, sig, self.on_signal)
        GLib.timeout_add(100, self.watch_link)
        self.t_start = time.monotonic()
        if os.environ.get("SKINROUGH_TELE_REPORT", "1") != "0":
            GLib.timeout_add_seconds(5, self.report)
        self.start_receiver()
        if not self.quitting:
            self.main.run()
        return self.exit_code


# ------------------------------------------------------------------ main

USAGE = {
    "bedside": "usage: tele-bedside.sh [--file VIDEO] [--device /dev/videoN] [--bitrate KBPS]\n"
               "                       [--passphrase-file F | --insecure] HOST:PORT",
    "station": "usage: tele-station.sh [--headless] [--haptic sim|hid] [--log FILE]\n"
               "                       [--record FILE.mp4] [--passphrase-file F | --insecure] PORT",
}


def main(argv):
    if len(argv) < 2 or argv[1] not in USAGE:
        sys.stderr.write("usage: tele.py bedside|station OPTIONS (see docs/tele.md)\n")
        return 2
    role = argv[1]
    prog = "tele-" + role
    try:
        opts = parse_args(role, argv[2:])
        passphrase = read_passphrase(prog, opts)
        wire_format()  # checked here, used later
        Gst.init(None)
        for el in ("srtsrc", "srtsink", "mpegtsmux", "tsdemux", "h264parse", "x264enc"):
            if Gst.ElementFactory.find(el) is None:
                raise UsageError("the GStreamer element '%s' is missing (install the packages of "
                                 "tools/ci/install-deps.sh)" % el)
        if role == "station":
            for el in ("skinstretch", "roughness", "hapticsink", "avdec_h264"):
                if Gst.ElementFactory.find(el) is None:
                    raise UsageError("the GStreamer element '%s' is missing (is GST_PLUGIN_PATH "
                                     "set to the build's gst-plugins folder?)" % el)
            app = Station(opts, passphrase)
        else:
            app = Bedside(opts, passphrase)
        return app.run()
    except UsageError as e:
        if e.args and e.args[0]:
            say(prog, "error: " + e.args[0])
            sys.stderr.write(USAGE[role] + "\n")
            return 2
        sys.stdout.write(USAGE[role] + "\n(see docs/tele.md)\n")
        return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
