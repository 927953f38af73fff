#pragma once
// The dashboard's pages: static HTML with a small script that polls the JSON API and builds the DOM from
// text nodes only, so that no job or file name is ever read as HTML.

#include <string_view>

namespace cgpip::dashboard {

std::string_view jobs_page();
std::string_view job_page();
std::string_view islands_page();
std::string_view style_sheet();
std::string_view page_script();

}  // namespace cgpip::dashboard
