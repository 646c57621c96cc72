"""Find the students and their files in a folder or a zip, in any of Moodle's layouts.

The zip is never extracted: entries are read in memory, each read bounded, so a name with ``..``,
an absolute path or a link cannot write anywhere and a zip bomb costs at most the bounds below;
an input with more than MAX_ENTRIES entries is refused before zipfile lists them.
Entry names are normalized (``\\`` to ``/``, drive letters, ``.``/``..`` and empty parts dropped,
Unicode NFC) only to group files by student.

Moodle layouts (``NAME`` has Moodle's ``_`` replaced by spaces, ``ID`` is the participant id of
the grading worksheet's ``Participant ID``):

- ≥ 4.1, "download submissions in folders": ``NAME_ID_assignsubmission_file/<subfolders>/<file>``
- 3.1–4.0: the same folder name with a trailing ``_``
- folders off: ``NAME_ID_assignsubmission_file_<filename>``
- online text: ``NAME_ID_assignsubmission_onlinetext[_]/onlinetext.html`` (or ``…_onlinetext.html``)

Outside Moodle: a folder of files (one student per file, named by its stem) or of per-student
folders (one student per folder).
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import stat
import struct
import unicodedata
import zipfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from typing import BinaryIO

from grader.errors import GraderError
from grader.fsutil import name_sort_key

#: Largest student file read, in bytes (the core's own reader checks the same bound).
MAX_FILE_BYTES = 256 * 1024
#: Most zip entries (or folder files) a batch reads: an input with more is refused, since the
#: students past the cap would silently get no report.
MAX_ENTRIES = 50_000
#: Most bytes read (uncompressed) from the whole input; further reads fail as "limit exceeded".
MAX_TOTAL_READ = 1024 * 1024 * 1024

_JUNK_PARTS = {"__macosx", ".ds_store", "thumbs.db", "desktop.ini", ".git", ".svn"}


class ReadLimitExceeded(Exception):
    """The whole input's read budget is used up (a zip bomb or an absurdly big download)."""


@dataclass(frozen=True)
class StudentFile:
    """One file of a submission: its path inside the submission, and how to read it (bounded)."""

    path: str
    size: int
    read: Callable[[int], bytes] = field(repr=False, compare=False)
    #: The Moodle plugin that exported it ("file", "onlinetext") or None outside Moodle.
    plugin: str | None = None
    #: Its (normalized) path in the input, e.g. ``Ana_123_assignsubmission_file/a/b.frag``.
    origin: str = ""
    #: A symbolic link: listed so the student hears about it, never read.
    link: bool = False


@dataclass
class Upload:
    """What one student uploaded, as found in the input (not yet a graded submission)."""

    key: str
    name: str
    participant: str | None
    #: The submission folder (or folder-off prefix) as named in the download, for feedback.zip.
    folder: str | None
    files: list[StudentFile] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


@dataclass
class Discovery:
    """Everything found in the input."""

    uploads: list[Upload]
    layout: str
    warnings: list[str]


class _Budget:
    def __init__(self, total: int) -> None:
        self.left = total

    def take(self, n: int) -> None:
        self.left -= n
        if self.left < 0:
            raise ReadLimitExceeded(f"the input's read limit of {MAX_TOTAL_READ} bytes is exceeded")


@dataclass(frozen=True)
class _Entry:
    parts: tuple[str, ...]
    size: int
    read: Callable[[int], bytes]
    #: "file", "link" (a symbolic link: never followed, shown to the student) or "dir".
    kind: str = "file"


def _no_read(limit: int) -> bytes:
    raise OSError("a symbolic link is not followed")


def normalize_entry_name(name: str) -> tuple[str, ...]:
    """The safe relative parts of an archive name: never absolute, never with ``..``."""
    name = unicodedata.normalize("NFC", name.replace("\\", "/"))
    parts = []
    for i, part in enumerate(name.split("/")):
        if i == 0 and re.fullmatch(r"[A-Za-z]:", part):
            continue
        if part in ("", ".", ".."):
            continue
        part = "".join(ch for ch in part if ch >= " " and ch != "\x7f")
        if part:
            parts.append(part)
    return tuple(parts)


def _fix_zip_name(info: zipfile.ZipInfo) -> str:
    """Entries without the UTF-8 flag are decoded as cp437 by zipfile; most are really UTF-8."""
    if info.flag_bits & 0x800:
        return info.filename
    try:
        return info.filename.encode("cp437").decode("utf-8")
    except (UnicodeEncodeError, UnicodeDecodeError):
        return info.filename


_EOCD = struct.Struct("<4s4H2LH")  # end of central directory
_EOCD64_LOCATOR = struct.Struct("<4sLQL")
_EOCD64 = struct.Struct("<4sQ2H2L4Q")
_CD_ENTRY = struct.Struct("<4s4B4HL2L5H2L")  # central directory file header


def _zip_entry_count(fh: BinaryIO, cap: int) -> int:
    """The central directory's entries, counted one by one and no further than ``cap + 1``.

    ``zipfile.ZipFile`` builds a list of every entry before anyone can look at their number; a
    zip of a million empty entries is refused here first. The declared total is not trusted
    (zipfile does not use it either). A damaged directory stops the count: zipfile says why.
    """
    fh.seek(0, os.SEEK_END)
    size = fh.tell()
    tail_len = min(size, _EOCD.size + 65535)
    fh.seek(size - tail_len)
    tail = fh.read(tail_len)
    at = tail.rfind(b"PK\x05\x06")
    if at < 0 or len(tail) - at < _EOCD.size:
        return 0
    eocd_pos = size - tail_len + at
    fields = _EOCD.unpack_from(tail, at)
    cd_size, cd_end = fields[5], eocd_pos
    if fields[4] == 0xFFFF or fields[5] == 0xFFFFFFFF or fields[6] == 0xFFFFFFFF:
        loc_at = at - _EOCD64_LOCATOR.size
        if loc_at >= 0 and tail[loc_at : loc_at + 4] == b"PK\x06\x07":
            fh.seek(eocd_pos - _EOCD64_LOCATOR.size - _EOCD64.size)
            rec = fh.read(_EOCD64.size)
            if len(rec) == _EOCD64.size and rec[:4] == b"PK\x06\x06":
                cd_size = _EOCD64.unpack(rec)[8]
                cd_end = eocd_pos - _EOCD64_LOCATOR.size - _EOCD64.size
    pos = cd_end - cd_size  # also right when something was prepended to the zip
    count = 0
    fh.seek(max(0, pos))
    while pos < cd_end and count <= cap:
        head = fh.read(_CD_ENTRY.size)
        if len(head) < _CD_ENTRY.size or head[:4] != b"PK\x01\x02":
            break
        name_len, extra_len, comment_len = _CD_ENTRY.unpack(head)[12:15]
        skip = name_len + extra_len + comment_len
        fh.seek(skip, os.SEEK_CUR)
        pos += _CD_ENTRY.size + skip
        count += 1
    return count


def _too_many(path: Path, what: str) -> GraderError:
    return GraderError(
        f"{path}: more than {MAX_ENTRIES} {what}; a batch reads at most {MAX_ENTRIES} "
        "(is this the right download?)"
    )


def _zip_entries(zf: zipfile.ZipFile, budget: _Budget, warnings: list[str]) -> Iterator[_Entry]:
    for info in zf.infolist():
        mode = info.external_attr >> 16
        name = _fix_zip_name(info)
        if info.is_dir():
            dparts = normalize_entry_name(name)
            if dparts:
                yield _Entry(dparts, 0, _no_read, "dir")
            continue
        if stat.S_ISLNK(mode):
            warnings.append(f"zip entry {name!r} is a symbolic link: not followed")
            lparts = normalize_entry_name(name)
            if lparts:
                yield _Entry(lparts, 0, _no_read, "link")
            continue
        if mode and not stat.S_ISREG(mode) and stat.S_IFMT(mode):
            warnings.append(f"zip entry {name!r} is not a regular file: ignored")
            continue
        parts = normalize_entry_name(name)
        if not parts:
            continue
        raw_parts = name.replace("\\", "/").split("/")
        if ".." in raw_parts or name.startswith("/") or re.match(r"[A-Za-z]:", name):
            warnings.append(f"zip entry {name!r} has an unsafe path: read as {'/'.join(parts)!r}")
        yield _Entry(parts, info.file_size, _zip_reader(zf, info, budget))


def _zip_reader(
    zf: zipfile.ZipFile, info: zipfile.ZipInfo, budget: _Budget
) -> Callable[[int], bytes]:
    def read(limit: int) -> bytes:
        # The declared size can lie; the stream is read in chunks and stopped at the limit.
        chunks: list[bytes] = []
        got = 0
        try:
            with zf.open(info) as fh:
                while got < limit:
                    chunk = fh.read(min(65536, limit - got))
                    if not chunk:
                        break
                    budget.take(len(chunk))
                    chunks.append(chunk)
                    got += len(chunk)
        except ReadLimitExceeded:
            raise  # the whole input's budget, not this entry's fault
        except Exception as exc:  # corrupt, encrypted (RuntimeError), zlib.error: the student's
            raise OSError(f"cannot read {info.filename!r} from the zip: {exc}") from exc
        return b"".join(chunks)

    return read


def _folder_entries(
    root: Path, budget: _Budget, warnings: list[str], exclude: Path | None
) -> Iterator[_Entry]:
    """Files under ``root`` (links listed, never followed); more than MAX_ENTRIES is refused."""
    count = 0
    excluded = exclude.resolve() if exclude else None
    for dirpath, dirnames, filenames in os.walk(root, followlinks=False):
        here = Path(dirpath)
        keep = []
        for d in sorted(dirnames):
            p = here / d
            if p.is_symlink():
                warnings.append(f"{p} is a symbolic link: ignored")
            elif excluded is not None and p.resolve() == excluded:
                continue
            else:
                keep.append(d)
        dirnames[:] = keep
        for name in sorted(filenames):
            p = here / name
            try:
                st = p.lstat()
            except OSError as exc:
                warnings.append(f"cannot stat {p}: {exc}")
                continue
            if stat.S_ISLNK(st.st_mode):
                warnings.append(f"{p} is a symbolic link: not followed")
                parts = normalize_entry_name(p.relative_to(root).as_posix())
                if parts:
                    yield _Entry(parts, 0, _no_read, "link")
                continue
            if not stat.S_ISREG(st.st_mode):
                continue
            count += 1
            if count > MAX_ENTRIES:
                raise _too_many(root, "files")
            rel = p.relative_to(root).as_posix()
            parts = normalize_entry_name(rel)
            if parts:
                yield _Entry(parts, st.st_size, _file_reader(p, budget))


def _file_reader(path: Path, budget: _Budget) -> Callable[[int], bytes]:
    def read(limit: int) -> bytes:
        flags = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0)
        fd = os.open(path, flags)
        try:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                raise OSError(f"{path} is not a regular file")
            chunks: list[bytes] = []
            got = 0
            while got < limit:
                chunk = os.read(fd, min(65536, limit - got))
                if not chunk:
                    break
                budget.take(len(chunk))
                chunks.append(chunk)
                got += len(chunk)
            return b"".join(chunks)
        finally:
            os.close(fd)

    return read


def _is_junk(parts: tuple[str, ...]) -> bool:
    for p in parts:
        low = p.lower()
        if low in _JUNK_PARTS:
            return True
    last = parts[-1]
    return last.startswith("._") or last.startswith("~$")


_MOODLE_RE = re.compile(
    r"^(?P<name>.+?)_(?P<id>\d+)_(?P<type>assign(?:submission|feedback))_(?P<plugin>[a-z0-9]+)"
    r"(?:_(?P<rest>.*))?$"
)


@dataclass(frozen=True)
class MoodlePart:
    """A path part in Moodle's ``fullname_participant_plugintype_pluginname[_rest]`` form."""

    name: str
    participant: str
    plugintype: str
    plugin: str
    rest: str
    trailing_underscore: bool


def parse_moodle_part(part: str) -> MoodlePart | None:
    """Parse one path part the way Moodle's feedback-zip importer does (split on ``_``, 5 ways)."""
    info = part.split("_", 4)
    if len(info) >= 4 and info[1].isdigit() and info[2].startswith("assign") and info[3]:
        rest = info[4] if len(info) == 5 else ""
        return MoodlePart(info[0], info[1], info[2], info[3], rest, len(info) == 5)
    m = _MOODLE_RE.match(part)  # a name with "_" in it (not made by Moodle, but seen)
    if m:
        rest = m.group("rest")
        return MoodlePart(
            m.group("name"),
            m.group("id"),
            m.group("type"),
            m.group("plugin"),
            rest or "",
            rest is not None,
        )
    return None


_UNSAFE_KEY = re.compile(r'[\\/:*?"<>|\x00-\x1f\x7f]')


def student_key(text: str) -> str:
    """A file-name-safe key that keeps spaces and Croatian letters."""
    key = _UNSAFE_KEY.sub("_", unicodedata.normalize("NFC", text)).strip(" .")
    while len(key.encode("utf-8")) > 180:
        key = key[:-1]
    return key or "unnamed"


def _strip_wrappers(entries: list[_Entry], *, is_zip: bool) -> list[_Entry]:
    """Drop a single common top-level folder (a TA who zipped the extracted download).

    It is a wrapper when it holds Moodle submission folders or, in a zip, several items; a
    folder given as PATH holding a single folder is taken as one student's folder.
    """
    while entries:
        if (
            any(e.kind == "dir" and len(e.parts) == 1 for e in entries)
            and len({e.parts[0] for e in entries}) == 1
        ):
            entries = [e for e in entries if not (e.kind == "dir" and len(e.parts) == 1)]
        firsts = {e.parts[0] for e in entries}
        if len(firsts) != 1 or any(len(e.parts) < 2 for e in entries):
            return entries
        if parse_moodle_part(next(iter(firsts))) is not None:
            return entries
        children = {e.parts[1] for e in entries}
        moodle_inside = any(parse_moodle_part(c) is not None for c in children)
        if not (moodle_inside or (is_zip and len(children) > 1)):
            return entries
        entries = [_Entry(e.parts[1:], e.size, e.read, e.kind) for e in entries if len(e.parts) > 1]
    return entries


@contextlib.contextmanager
def discover(path: Path, *, exclude: Path | None = None) -> Iterator[Discovery]:
    """Find the uploads under ``path`` (a folder or a zip), readable while the ``with`` lasts.

    The zip is closed on every way out, a failure while listing it included.
    """
    warnings: list[str] = []
    budget = _Budget(MAX_TOTAL_READ)
    with contextlib.ExitStack() as stack:
        if path.is_dir():
            entries = list(_folder_entries(path, budget, warnings, exclude))
        elif path.is_file() and zipfile.is_zipfile(path):
            try:
                fh = stack.enter_context(open(path, "rb"))
                if _zip_entry_count(fh, MAX_ENTRIES) > MAX_ENTRIES:
                    raise _too_many(path, "entries")
                zf = stack.enter_context(zipfile.ZipFile(fh))
            except (zipfile.BadZipFile, OSError) as exc:
                raise GraderError(f"{path}: not a readable zip file: {exc}") from exc
            entries = list(_zip_entries(zf, budget, warnings))
        elif path.exists():
            raise GraderError(f"{path}: not a folder or a zip file")
        else:
            raise GraderError(f"{path}: no such file or folder")
        entries = [e for e in entries if not _is_junk(e.parts)]
        entries = _strip_wrappers(entries, is_zip=not path.is_dir())
        uploads, layout = _group(entries, warnings)
        _open_nested(uploads, budget, warnings)
        if layout == "plain" and path.is_dir():
            uploads += _empty_folders(path, uploads, exclude)
            uploads.sort(key=lambda u: name_sort_key(u.name))
        yield Discovery(uploads, layout, warnings)


#: A zip inside a student's upload (a project folder zipped) is opened, within bounds of its
#: own: this deep, this big (compressed), this many entries; its entries are contained like
#: the outer zip's (normalize_entry_name) and read through the same whole-input budget.
NESTED_DEPTH = 2
NESTED_MAX_BYTES = 32 * 1024 * 1024
NESTED_MAX_ENTRIES = 2_000


def _open_nested(uploads: list[Upload], budget: _Budget, warnings: list[str]) -> None:
    """Add the files of the zips inside each upload to it, as ``project.zip/src/a.frag``."""
    for up in uploads:
        queue = [(f, 1) for f in up.files if f.path.lower().endswith(".zip") and not f.link]
        while queue:
            f, depth = queue.pop(0)
            inner, note = _nested_files(f, budget)
            if note:
                up.notes.append(note)
            up.files.extend(inner)
            if depth < NESTED_DEPTH:
                queue += [(g, depth + 1) for g in inner if g.path.lower().endswith(".zip")]


def _nested_files(f: StudentFile, budget: _Budget) -> tuple[list[StudentFile], str]:
    if f.size > NESTED_MAX_BYTES:
        return [], f"{f.path} was not opened: larger than {NESTED_MAX_BYTES // 2**20} MiB"
    try:
        data = f.read(NESTED_MAX_BYTES + 1)
    except (OSError, ReadLimitExceeded) as exc:
        return [], f"{f.path} was not opened: {exc}"
    if len(data) > NESTED_MAX_BYTES:
        return [], f"{f.path} was not opened: larger than {NESTED_MAX_BYTES // 2**20} MiB"
    try:
        zf = zipfile.ZipFile(io.BytesIO(data))
        infos = zf.infolist()
    except (zipfile.BadZipFile, OSError, ValueError) as exc:
        return [], f"{f.path} is not a readable zip: {exc}"
    if len(infos) > NESTED_MAX_ENTRIES:
        return [], f"{f.path} was not opened: more than {NESTED_MAX_ENTRIES} entries"
    out: list[StudentFile] = []
    said: list[str] = []
    for e in _zip_entries(zf, budget, said):
        if e.kind == "dir" or _is_junk(e.parts):
            continue
        path = f"{f.path}/{'/'.join(e.parts)}"
        out.append(
            StudentFile(
                path, e.size, e.read, f.plugin, f"{f.origin}/{'/'.join(e.parts)}", e.kind == "link"
            )
        )
    return out, "; ".join(f"in {f.path}: {w}" for w in said)


def _empty_folders(path: Path, found: list[Upload], exclude: Path | None) -> list[Upload]:
    """An empty per-student folder is a student without files: they get a report too."""
    known = {u.name for u in found}
    empty = []
    for child in sorted(path.iterdir()):
        name = unicodedata.normalize("NFC", child.name)
        if (
            child.is_dir()
            and not child.is_symlink()
            and name not in known
            and not _is_junk((name,))
            and not name.startswith(".")
            and (exclude is None or child.resolve() != exclude.resolve())
        ):
            empty.append(Upload(key=student_key(name), name=name, participant=None, folder=name))
    return empty


def _group(entries: list[_Entry], warnings: list[str]) -> tuple[list[Upload], str]:
    by_key: dict[tuple[str, str | None], Upload] = {}
    ident: tuple[str, str | None]
    folder: str | None
    layouts: set[str] = set()
    others: list[_Entry] = []
    for e in entries:
        for i, part in enumerate(e.parts):
            mp = parse_moodle_part(part)
            if mp is None or mp.plugintype != "assignsubmission":
                continue
            is_file = i == len(e.parts) - 1 and e.kind != "dir"
            if is_file:
                rel = mp.rest or part
                folder = f"{mp.name}_{mp.participant}_{mp.plugintype}_{mp.plugin}"
                layouts.add("moodle-flat")
            else:
                rel = "/".join(((mp.rest,) if mp.rest else ()) + e.parts[i + 1 :])
                folder = part
                layouts.add("moodle-3.x" if mp.trailing_underscore else "moodle-4.1")
            ident = (unicodedata.normalize("NFC", mp.name), mp.participant)
            sub = by_key.get(ident)
            if sub is None:
                sub = Upload(key="", name=ident[0], participant=mp.participant, folder=folder)
                by_key[ident] = sub
            elif mp.plugin == "file" and sub.folder and "_onlinetext" in sub.folder:
                sub.folder = folder  # prefer the file plugin's folder for feedback.zip
            if e.kind != "dir":
                sub.files.append(
                    StudentFile(rel, e.size, e.read, mp.plugin, "/".join(e.parts), e.kind == "link")
                )
            break
        else:
            others.append(e)

    if by_key:
        for e in others:
            if e.kind == "dir":
                continue
            warnings.append(f"{'/'.join(e.parts)}: not in a Moodle submission folder: ignored")
        layout = "moodle" if len(layouts) != 1 else next(iter(layouts))
        if len(layouts) > 1:
            layout = "moodle-mixed"
    else:
        layout = "plain"
        for e in others:
            if e.kind == "dir" and len(e.parts) > 1:
                continue
            if e.kind == "dir":
                ident, folder = (e.parts[0], None), e.parts[0]
                if ident not in by_key:
                    by_key[ident] = Upload(key="", name=e.parts[0], participant=None, folder=folder)
                continue
            if len(e.parts) == 1:
                stem = PurePosixPath(e.parts[0]).stem or e.parts[0]
                ident = (stem, None)
                folder = None
                rel = e.parts[0]
            else:
                ident = (e.parts[0], None)
                folder = e.parts[0]
                rel = "/".join(e.parts[1:])
            sub = by_key.get(ident)
            if sub is None:
                sub = Upload(key="", name=ident[0], participant=None, folder=folder)
                by_key[ident] = sub
            sub.files.append(
                StudentFile(rel, e.size, e.read, None, "/".join(e.parts), e.kind == "link")
            )

    subs = sorted(by_key.values(), key=lambda s: (name_sort_key(s.name), s.participant or ""))
    seen: set[str] = set()
    for s in subs:
        base = student_key(f"{s.name}_{s.participant}" if s.participant else s.name)
        key, n = base, 1
        while key.casefold() in seen:
            n += 1
            key = f"{base} ({n})"
        seen.add(key.casefold())
        s.key = key
        s.files.sort(key=lambda f: f.path)
    return subs, layout
