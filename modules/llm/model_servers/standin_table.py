"""The stand-in's knowledge (standin_server.py): the coco_annotations table (load_table checks
it) and Annotations, the Housekeep annotators' placement weights h looked up per object and
option (missing entries: the mean of the object's known values of that kind, 0.5 if unknown)."""

import json


# ------------------------------------------------------------------------------ the table

def snake(text):
    return "_".join(text.strip().lower().split())


def load_table(path):
    """The coco_annotations JSON; raises ValueError naming the file and the problem."""
    try:
        with open(path, "r", encoding="utf-8") as f:
            t = json.load(f)
    except OSError as e:
        raise ValueError("%s: cannot read the annotation table: %s" % (path, e.strerror))
    except (ValueError, UnicodeDecodeError) as e:
        raise ValueError("%s: not JSON: %s" % (path, e))
    objs = t.get("objects") if isinstance(t, dict) else None
    if not isinstance(objs, dict) or not objs:
        raise ValueError("%s: expected {\"objects\": {OBJ: {\"rooms\": ..., "
                         "\"receptacles\": ...}}} with at least one object" % path)
    for o, e in objs.items():
        rooms = e.get("rooms", {}) if isinstance(e, dict) else None
        recs = e.get("receptacles", {}) if isinstance(e, dict) else None
        ok = isinstance(rooms, dict) and isinstance(recs, dict)
        ok = ok and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                        for v in rooms.values())
        ok = ok and all(isinstance(r, dict) and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in r.values())
            for r in recs.values())
        if not ok:
            raise ValueError("%s: object '%s': expected \"rooms\": {ROOM: number} and "
                             "\"receptacles\": {ROOM: {RECEPTACLE: number}}" % (path, o))
    return t


class Annotations:
    def __init__(self, table):
        self.objects = table["objects"]
        self.names = sorted(self.objects)
        rooms = set()
        for e in self.objects.values():
            rooms.update(e.get("rooms", {}))
            rooms.update(e.get("receptacles", {}))
        self.room_types = rooms

    def _mean(self, values):
        values = list(values)
        return sum(values) / len(values) if values else 0.5

    def weights(self, obj, options):
        """h over the parsed options [(kind, room, receptacle)], unnormalised."""
        e = self.objects.get(obj)
        if e is None:
            return [0.5] * len(options)
        rooms = e.get("rooms", {})
        recs = e.get("receptacles", {})
        room_mean = self._mean(rooms.values())
        rec_mean = self._mean(v for r in recs.values() for v in r.values())
        h = []
        for kind, room, rec in options:
            if kind == "room":
                h.append(float(rooms.get(room, room_mean)))
            else:
                h.append(float(recs.get(room, {}).get(rec, rec_mean)))
        return h

    def parse_option(self, text):
        """(kind, room, receptacle) for one option line's text."""
        low = text.strip().lower()
        p = low.rfind(" in ")
        if p > 0:
            room = snake(low[p + 4:])
            if room in self.room_types and low[:p].strip():
                return ("surface", room, snake(low[:p]))
        return ("room", snake(low), None)
