"""Moodle's offline-grading import, ported line by line to test our files against.

Ported from moodle/moodle (commits as stored in the code index, see docs/moodle.md):
- ``mod/assign/feedback/offline/importgradeslib.php`` @ 452e36fcf584677c104e53bc9998e8b53f7533e8,
  ``assignfeedback_offline_grade_importer::init()`` (columns matched by ``==`` against
  ``get_string('grade')``, ``get_string('recordid', 'assign')``,
  ``get_string('lastmodifiedgrade', 'assign')``; ``return false`` when one is missing) and
  ``next()`` (``$id = substr($idstr, strlen(get_string('hiddenuser', 'assign')))``,
  ``$result->modified = strtotime(...)``, feedback fields by the plugin's description);
- ``mod/assign/feedback/offline/locallib.php`` @ 070d431771c2e6248881edffa4ee3a153ae9f052,
  ``process_import_grades()``: ``unformat_float`` of the grade, then skip when the grade is
  unchanged, empty or negative, stale (``$usergrade->timemodified > ($modified + 60)``), locked,
  or out of range (``$record->grade > $this->assignment->get_instance()->grade``); feedback is
  written unless the row is stale.
- The CSV is read by ``csv_import_reader::load_csv_content($csvdata, 'utf-8', 'comma')``: a
  comma-separated file (a worksheet saved with ``;`` is one column to Moodle).

Only the rules are ported; users, capabilities and the database are a dict.
"""

from __future__ import annotations

import csv
import datetime as _dt
import io
from dataclasses import dataclass, field

#: The strings the importer compares with, per language pack: en as Moodle ships it, and a
#: second language (its strings illustrative: the tests need only that they differ).
STRINGS = {
    "en": {
        "grade": "Grade",
        "recordid": "Identifier",
        "lastmodifiedgrade": "Last modified (grade)",
        "hiddenuser": "Participant ",
        "feedbackcomments": "Feedback comments",
    },
    "hr": {
        "grade": "Ocjena",
        "recordid": "Identifikator",
        "lastmodifiedgrade": "Zadnja izmjena (ocjena)",
        "hiddenuser": "Sudionik ",
        "feedbackcomments": "Komentari povratne informacije",
    },
}


@dataclass
class Site:
    """What the importer reads from Moodle: the assignment's maximum, each participant's
    current grade, comment and grade time (``unique id -> ...``)."""

    max_grade: float
    grades: dict[int, float | None] = field(default_factory=dict)
    comments: dict[int, str] = field(default_factory=dict)
    modified: dict[int, float] = field(default_factory=dict)  # unix time of the grade


@dataclass
class Outcome:
    imported: dict[int, float] = field(default_factory=dict)
    comments: dict[int, str] = field(default_factory=dict)
    skipped: dict[int, str] = field(default_factory=dict)  # participant -> why


class ImportRefused(Exception):
    """init() returned false: Moodle shows "invalidgradeimport"."""


def _strtotime(value: str) -> float | None:
    """The formats our files and Moodle's exports use, as PHP's strtotime reads them."""
    v = value.strip()
    try:
        return _dt.datetime.fromisoformat(v).timestamp()
    except ValueError:
        pass
    for fmt in ("%A, %d %B %Y, %I:%M %p",):  # userdate()'s English strftimedaydatetime
        try:
            return _dt.datetime.strptime(v, fmt).replace(tzinfo=_dt.timezone.utc).timestamp()
        except ValueError:
            continue
    return None  # PHP's false: compares as 0


def _unformat_float(value: str) -> float | str:
    v = value.strip()
    if v == "":
        return ""
    try:
        return float(v.replace(",", "."))
    except ValueError:
        return ""


def import_grades(
    data: bytes, site: Site, *, lang: str = "en", ignoremodified: bool = False
) -> Outcome:
    strings = STRINGS[lang]
    text = data.decode("utf-8").lstrip("\ufeff")
    rows = list(csv.reader(io.StringIO(text)))  # 'comma'
    if not rows:
        raise ImportRefused("empty file")
    columns = rows[0]
    gradeindex = idindex = modifiedindex = -1
    feedbackindex = -1
    for index, column in enumerate(columns):
        if column == strings["feedbackcomments"]:
            feedbackindex = index
        if column == strings["grade"]:
            gradeindex = index
        if column == strings["recordid"]:
            idindex = index
        if column == strings["lastmodifiedgrade"]:
            modifiedindex = index
    if idindex < 0 or gradeindex < 0 or modifiedindex < 0:
        raise ImportRefused(f"columns not found for language {lang}: {columns}")
    out = Outcome()
    for record in rows[1:]:
        if len(record) <= max(idindex, gradeindex, modifiedindex):
            continue
        idstr = record[idindex]
        tail = idstr[len(strings["hiddenuser"]) :]
        if not tail.strip().isdigit():
            continue  # get_user_id_for_uniqueid() finds nobody
        uid = int(tail)
        if uid not in site.grades:
            continue  # not a participant
        modified = _strtotime(record[modifiedindex]) or 0.0
        grade = _unformat_float(record[gradeindex])
        current = site.grades[uid]
        stale = uid in site.modified and site.modified[uid] > modified + 60
        if current is not None and grade != "" and current == grade:
            out.skipped[uid] = "unchanged"
        elif grade == "" or (isinstance(grade, float) and grade < 0):
            out.skipped[uid] = "empty"
        elif not ignoremodified and stale:
            out.skipped[uid] = "stale"
        elif isinstance(grade, float) and grade > site.max_grade:
            out.skipped[uid] = "out of range"
        else:
            assert isinstance(grade, float)
            out.imported[uid] = grade
        if (ignoremodified or not stale) and feedbackindex > 0:  # !empty($details['index'])
            new = record[feedbackindex]
            if new != site.comments.get(uid, ""):
                out.comments[uid] = new
    return out
