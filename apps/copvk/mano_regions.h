#pragma once
// The MANO contact regions shipped in assets/mano_contact_regions.json, embedded at build time.
namespace copvk::cli {
const char* mano_contact_regions_json();
}
