#pragma once
// What the papers show for the figures the shipped specs reproduce, keyed by the
// specs' sweep names; the report prints it above the sweep's figures, whose captions
// say (with numbers from the database) what this run shows.

#include <string>

namespace ctrlsweep::reports {

// "" for a sweep that reproduces nothing in particular.
std::string paper_reference(const std::string& sweep_name);

}  // namespace ctrlsweep::reports
