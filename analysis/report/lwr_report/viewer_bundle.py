"""The viewer's page template with three.js in it (lwr-report --viewer).

The build (analysis/CMakeLists.txt) runs this file once:

    python3 viewer_bundle.py THREE_DIR OUT.html

and writes OUT.html: viewer_template.html with three.min.js and its
OrbitControls (three.js r111 from Debian's libjs-three, THREE_DIR
/usr/share/javascript/three; or npm's `three` package folder, which has
build/three.min.js) and the viewer's own scripts (viewer_scene.js,
viewer_ui.js) embedded; only the runs' data and the title are left for
viewer.py to fill in. So a report needs no /usr/share/javascript at run time.
A missing file is exit 1 with a message naming it and the CMake variable
LWR_THREE_DIR. Standard library only: it runs before anything is installed
for the report.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TEMPLATE = os.path.join(HERE, "viewer_template.html")
OWN_SCRIPTS = (("/*@VIEWER_JS@*/", "viewer_scene.js"), ("/*@VIEWER_UI_JS@*/", "viewer_ui.js"))
ORBIT = os.path.join("examples", "js", "controls", "OrbitControls.js")  # r111's non-module controls


class BundleError(Exception):
    """A file the page needs is missing."""


def three_files(three_dir):
    """The paths of three.min.js and OrbitControls.js in `three_dir` (Debian's or npm's layout)."""
    candidates = [os.path.join(three_dir, "three.min.js"), os.path.join(three_dir, "build", "three.min.js")]
    three = next((p for p in candidates if os.path.isfile(p)), None)
    orbit = os.path.join(three_dir, ORBIT)
    for path, name in ((three, candidates[0]), (orbit if os.path.isfile(orbit) else None, orbit)):
        if path is None:
            raise BundleError(f"'{name}' not found; allowed: three.js r111 with examples/js/controls "
                              "(Debian's libjs-three: scripts/setup.sh installs it, or npm's three@0.111), "
                              "its folder given as LWR_THREE_DIR")
    return three, orbit


def read(path):
    with open(path, encoding="utf-8") as fh:
        return fh.read()


def bundled_template(three_dir):
    """The page template with three.js, OrbitControls and the viewer's scripts embedded."""
    html = read(TEMPLATE)
    three, orbit = three_files(three_dir)
    parts = [("/*@THREE_JS@*/", read(three)), ("/*@ORBIT_JS@*/", read(orbit))]
    parts += [(key, read(os.path.join(HERE, name))) for key, name in OWN_SCRIPTS]
    for key, text in parts:
        if key not in html:
            raise BundleError(f"{TEMPLATE} lacks {key}")
        html = html.replace(key, text.replace("</script", "<\\/script"), 1)  # no "</script>" ends a script early
    return html


def main(argv):
    if len(argv) != 2:
        print("usage: viewer_bundle.py THREE_DIR OUT.html", file=sys.stderr)
        return 2
    three_dir, out = argv
    try:
        html = bundled_template(three_dir)
    except BundleError as e:
        print(f"viewer_bundle.py: the viewer page needs three.js: {e}", file=sys.stderr)
        return 1
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out + ".tmp", "w", encoding="utf-8") as fh:
        fh.write(html)
    os.replace(out + ".tmp", out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
