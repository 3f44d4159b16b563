// Decodes every event of an LCM log with the project's generated Java types, as lcm-spy
// does: the class is found by the fingerprint in the first 8 bytes of the payload. Fails if
// an event matches no class, decodes to the wrong utime, or a project type is missing.
import java.io.DataInputStream;
import java.io.ByteArrayInputStream;
import java.util.HashMap;
import java.util.Map;
import java.util.TreeSet;
import lcm.logging.Log;

public class DecodeLog {
  public static void main(String[] args) throws Exception {
    Map<Long, Class<?>> byFingerprint = new HashMap<>();
    TreeSet<String> expected = new TreeSet<>();
    for (int i = 1; i < args.length; i++) {
      Class<?> cls = Class.forName("pbvs." + args[i]);
      byFingerprint.put(cls.getField("LCM_FINGERPRINT").getLong(null), cls);
      expected.add(args[i]);
    }
    Log log = new Log(args[0], "r");
    TreeSet<String> decoded = new TreeSet<>();
    long index = 0;
    while (true) {
      Log.Event event;
      try {
        event = log.readNext();
      } catch (java.io.EOFException end) {
        break;
      }
      long fingerprint = new DataInputStream(new ByteArrayInputStream(event.data)).readLong();
      Class<?> cls = byFingerprint.get(fingerprint);
      if (cls == null) throw new RuntimeException(event.channel + ": expected a project type, received fingerprint " + Long.toHexString(fingerprint));
      Object message = cls.getConstructor(byte[].class).newInstance((Object) event.data);
      long utime = cls.getField("utime").getLong(message);
      if (utime != 1000 + index) throw new RuntimeException(event.channel + ": expected utime " + (1000 + index) + ", received " + utime);
      if (!event.channel.equals(cls.getSimpleName())) throw new RuntimeException("channel " + event.channel + " decoded as " + cls.getSimpleName());
      decoded.add(cls.getSimpleName());
      index++;
    }
    if (!decoded.equals(expected)) throw new RuntimeException("expected " + expected + ", decoded " + decoded);
    System.out.println("decoded " + index + " events of " + decoded.size() + " project types: " + decoded);
  }
}
