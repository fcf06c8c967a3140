"""The rerun recording of a run: the recorder (`record`), what it draws
(`picture`: colours, histograms, fields; `layout`: the viewer's blueprint;
`columns`: rows sent as columns), the thread that turns frames into pictures
while the engine goes on (`pipeline`), and rerun's web viewer (`webview`).
rerun loads only where a recording is made: nothing is imported here."""
