#pragma once
// The vector back end of the charts (chart.h): a ChartSpec as an SVG
// document, for papers. Every position comes from the same layout as the
// PNG's (ChartAxes), so both show the same chart; text is SVG text (a
// sans-serif font sized like the PNG's), escaped.

#include <string>

#include "app/render/chart.h"

namespace cot::render {

std::string chart_svg(const ChartSpec& chart);

// `text` with &, <, >, " and ' as XML entities.
std::string xml_escaped(const std::string& text);

}  // namespace cot::render
