// The project's line charts (scenario/src/chart.cpp, the figures of irk run) for Python: irk
// campaign's report draws its figures with them, PNG and SVG.

#include "common.hpp"

#include "irk/scenario/chart.hpp"
#include "irk/scenario/figures.hpp"

namespace irk::python {

namespace {

// One panel from {"ylabel": str, "series": [{"label": str, "x": [...], "y": [...]}, ...]}: the k-th
// series of a panel in method k's colour and line, as irk run's figures draw method k.
Panel panelArg(const py::dict& panel) {
  Panel p;
  if (panel.contains("ylabel")) p.ylabel = py::cast<std::string>(panel["ylabel"]);
  if (panel.contains("note")) p.note = py::cast<std::string>(panel["note"]);
  std::size_t k = 0;
  for (const py::handle& item : py::cast<py::list>(panel["series"])) {
    const py::dict series = py::cast<py::dict>(item);
    Series s;
    s.label = py::cast<std::string>(series["label"]);
    s.x = py::cast<std::vector<double>>(series["x"]);
    s.y = py::cast<std::vector<double>>(series["y"]);
    if (s.x.size() != s.y.size()) throw InputError("chart: series '" + s.label + "': x and y differ in length");
    s.color = methodColour(k);
    methodPattern(k++, s);
    p.series.push_back(std::move(s));
  }
  return p;
}

}  // namespace

void bindChart(py::module_& m) {
  m.def(
      "write_chart",
      [](const std::string& path, const std::string& title, const std::string& xlabel, const py::list& panels,
         int width, int panel_height) {
        Chart chart;
        chart.title = title;
        chart.xlabel = xlabel;
        chart.width = width;
        chart.panel_height = panel_height;
        for (const py::handle& panel : panels) chart.panels.push_back(panelArg(py::cast<py::dict>(panel)));
        if (chart.panels.empty()) throw InputError("chart: no panels");
        const Image image = [&] {
          py::gil_scoped_release release;
          return renderChart(chart);
        }();
        const bool svg = path.size() > 4 && path.compare(path.size() - 4, 4, ".svg") == 0;
        svg ? image.writeSvg(path) : image.writePng(path);
      },
      py::arg("path"), py::arg("title"), py::arg("xlabel"), py::arg("panels"), py::kw_only(), py::arg("width") = 900,
      py::arg("panel_height") = 220,
      "Writes a line chart as irk run's figures are drawn (PNG, or SVG for a path ending in .svg): panels\n"
      "[{'ylabel': str, 'note': str, 'series': [{'label': str, 'x': [...], 'y': [...]}]}], series k in method k's\n"
      "colour and line.");
}

}  // namespace irk::python
