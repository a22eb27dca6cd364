// SpyTableDump: runs lcm-spy (lcm.spy.Spy from /usr/share/java/lcm.jar) inside this JVM and
// reads back lcm-spy's own channel table, so scripts can check what lcm-spy shows without
// looking at the screen. lcm-spy itself prints only "Found N LCM types" / "Found N plugins".
//
// Every period it walks the Swing windows titled "LCM Spy" and reads each JTable cell as
// displayed (Channel, Type, Num Msgs, Hz, 1/Hz, Jitter, Bandwidth, Undecodable; Type is the
// short name of the class lcm-spy decoded the channel with, or "?? <fingerprint>" when no
// class on the classpath has that fingerprint). The table shows only the short name, so the
// fully qualified class and the fingerprint come from the same lcm-spy instance's own
// channel records (Spy.channelList, read by reflection). Then it
//   - prints "lcm-spy: channel CH type TYPE class PKG.TYPE fingerprint 0x.." once per new
//     (channel, class) pair;
//   - rewrites the table as TSV to -Dcoco.spy.table=FILE (header first, plus the columns
//     Class and Fingerprint).
// Arguments: [-l URL | --lcm-url URL | --lcm-url=URL], as lcm-spy. Used by scripts/spy.sh.
import java.awt.Component;
import java.awt.Container;
import java.awt.Frame;
import java.awt.Window;
import java.io.IOException;
import java.lang.reflect.Field;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.nio.file.Paths;
import java.nio.file.StandardCopyOption;
import java.util.ArrayList;
import java.util.HashMap;
import java.util.HashSet;
import java.util.List;
import java.util.Map;
import java.util.Set;
import javax.swing.JTable;
import javax.swing.SwingUtilities;

public class SpyTableDump {
  public static void main(String[] args) throws Exception {
    String tablePath = System.getProperty("coco.spy.table");
    long periodMs = Long.parseLong(System.getProperty("coco.spy.period_ms", "500"));
    String url = null;
    for (int i = 0; i < args.length; ++i) {
      if (args[i].startsWith("--lcm-url=")) url = args[i].substring(10);
      else if ((args[i].equals("-l") || args[i].equals("--lcm-url")) && i + 1 < args.length)
        url = args[++i];
      else throw new IllegalArgumentException("SpyTableDump: unknown argument " + args[i]);
    }
    // What lcm.spy.Spy.main does, keeping the instance to read its channel records.
    final lcm.spy.Spy spy = new lcm.spy.Spy(url);
    Field listField = lcm.spy.Spy.class.getDeclaredField("channelList");
    listField.setAccessible(true);
    Set<String> seen = new HashSet<>();
    while (true) {
      Thread.sleep(periodMs);
      final List<String[]> rows = new ArrayList<>();
      final boolean[] found = {false};
      final Map<String, lcm.spy.ChannelData> records = new HashMap<>();
      SwingUtilities.invokeAndWait(() -> {
        found[0] = collect(rows);
        try {
          for (Object o : (List<?>) listField.get(spy)) {
            lcm.spy.ChannelData cd = (lcm.spy.ChannelData) o;
            records.put(cd.name, cd);
          }
        } catch (IllegalAccessException e) {
          throw new IllegalStateException(e);
        }
      });
      if (!found[0]) continue;
      StringBuilder tsv = new StringBuilder();
      for (int i = 0; i < rows.size(); ++i) {
        String[] r = rows.get(i);
        String cls = "Class", fp = "Fingerprint";
        if (i > 0) {  // rows.get(0) is the header
          lcm.spy.ChannelData cd = records.get(r[0]);
          cls = cd == null || cd.cls == null ? "-" : cd.cls.getName();
          fp = cd == null ? "-" : String.format("0x%016x", cd.fingerprint);
        }
        tsv.append(String.join("\t", r)).append('\t').append(cls).append('\t').append(fp)
            .append('\n');
        if (i == 0 || r.length < 2) continue;
        if (seen.add(r[0] + "\t" + cls)) {
          System.out.println("lcm-spy: channel " + r[0] + " type " + r[1] + " class " + cls
                             + " fingerprint " + fp);
          System.out.flush();
        }
      }
      if (tablePath != null) writeAtomic(Paths.get(tablePath), tsv.toString());
    }
  }

  // Runs on the Swing thread: the table model is only safe to read there.
  static boolean collect(List<String[]> rows) {
    boolean found = false;
    for (Window w : Window.getWindows()) {
      if (w instanceof Frame && "LCM Spy".equals(((Frame) w).getTitle())) {
        found = true;
        findTables(w, rows);
      }
    }
    return found;
  }

  static void findTables(Component c, List<String[]> rows) {
    if (c instanceof JTable) {
      JTable t = (JTable) c;
      String[] header = new String[t.getColumnCount()];
      for (int k = 0; k < header.length; ++k) header[k] = t.getColumnName(k);
      rows.add(header);
      for (int r = 0; r < t.getRowCount(); ++r) {
        String[] row = new String[header.length];
        for (int k = 0; k < header.length; ++k) {
          Object v = t.getValueAt(r, k);
          row[k] = v == null ? "" : v.toString().trim().replace('\t', ' ');
        }
        rows.add(row);
      }
    }
    if (c instanceof Container) {
      for (Component child : ((Container) c).getComponents()) findTables(child, rows);
    }
  }

  static void writeAtomic(Path p, String text) throws IOException {
    Path tmp = p.resolveSibling(p.getFileName() + ".tmp");
    Files.write(tmp, text.getBytes(StandardCharsets.UTF_8));
    Files.move(tmp, p, StandardCopyOption.REPLACE_EXISTING, StandardCopyOption.ATOMIC_MOVE);
  }
}
