#include "exchange/message.hpp"
#include "exchange/value_check.hpp"
#include "fill.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <hdf5.h>

using namespace mush::exchange;

namespace {
const std::map<std::string, size_t> small_dims{{"n_bodies", 7},   {"n_circles", 14}, {"n_walls", 3},
                                               {"n_membrane", 5}, {"ny", 6},         {"nx", 9}};

// Finds `needle` in the image and overwrites it (to forge versions, units, names).
void patch(std::vector<std::byte>& img, const std::string& needle, const std::string& with) {
    REQUIRE(needle.size() == with.size());
    auto* b = reinterpret_cast<char*>(img.data());
    for (size_t i = 0; i + needle.size() <= img.size(); ++i)
        if (std::memcmp(b + i, needle.data(), needle.size()) == 0) {
            std::memcpy(b + i, with.data(), with.size());
            return;
        }
    FAIL("needle not found: " << needle);
}
} // namespace

TEST_CASE("every schema round-trips through an HDF5 file image") {
    for (const auto* spec : all_messages()) {
        Message m = filled_message(*spec, small_dims, 42);
        auto img = m.encode();
        Message back = Message::decode(*spec, img.data(), img.size());
        CHECK(back == m);
        CHECK(back.step == 42);
    }
}

TEST_CASE("a message with a missing dataset or inconsistent shape is refused by name") {
    Message m(lbm_input());
    m.put("solid_fraction", std::vector<double>(6 * 9, 0.5), {6, 9});
    m.put("node_kind", std::vector<uint8_t>(6 * 9, 0), {6, 9});
    try {
        (void)m.encode();
        FAIL("encoded an incomplete message");
    } catch (const SchemaError& e) {
        CHECK(std::string(e.what()).find("'solid_velocity' is missing") != std::string::npos);
    }
    m.put("solid_velocity", std::vector<double>(5 * 9 * 2, 0.0), {5, 9, 2});
    try {
        (void)m.encode();
        FAIL("encoded an inconsistent message");
    } catch (const SchemaError& e) {
        std::string msg = e.what();
        CHECK(msg.find("ny = 5") != std::string::npos);
        CHECK(msg.find("solid_fraction") != std::string::npos);
    }
    CHECK_THROWS_AS(m.put("solid_fraction", std::vector<int64_t>(54), {6, 9}), SchemaError);
    CHECK_THROWS_AS(m.put("no_such_thing", std::vector<double>(54), {6, 9}), SchemaError);
}

TEST_CASE("decode refuses the wrong message, the wrong units and garbage") {
    Message m = filled_message(dem_input(), small_dims, 1);
    auto img = m.encode();
    try {
        (void)Message::decode(dem_state(), img.data(), img.size());
        FAIL("decoded the wrong message");
    } catch (const SchemaError& e) {
        CHECK(std::string(e.what()).find("expected message 'dem_state'") != std::string::npos);
    }
    auto forged = img;
    patch(forged, "N m", "N s");
    try {
        (void)Message::decode(dem_input(), forged.data(), forged.size());
        FAIL("decoded wrong units");
    } catch (const SchemaError& e) {
        CHECK(std::string(e.what()).find("'N s'") != std::string::npos);
    }
    std::vector<std::byte> junk(1000, std::byte{0x5a});
    CHECK_THROWS_AS(Message::decode(dem_input(), junk.data(), junk.size()), SchemaError);
    auto truncated = img;
    truncated.resize(img.size() / 2);
    CHECK_THROWS_AS(Message::decode(dem_input(), truncated.data(), truncated.size()), SchemaError);
}

TEST_CASE("a message written by another schema version is refused with both versions") {
    // Write an image by hand with schema_version = 99.
    Message m = filled_message(dem_input(), small_dims, 3);
    auto img = m.encode();
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_core(fapl, 1 << 16, 0);
    H5Pset_file_image(fapl, img.data(), img.size());
    hid_t f = H5Fopen("forged", H5F_ACC_RDWR, fapl);
    REQUIRE(f >= 0);
    hid_t a = H5Aopen(f, "schema_version", H5P_DEFAULT);
    int64_t v = 99;
    H5Awrite(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a);
    H5Fflush(f, H5F_SCOPE_GLOBAL);
    ssize_t n = H5Fget_file_image(f, nullptr, 0);
    std::vector<std::byte> out(static_cast<size_t>(n));
    H5Fget_file_image(f, out.data(), out.size());
    H5Fclose(f);
    H5Pclose(fapl);
    try {
        (void)Message::decode(dem_input(), out.data(), out.size());
        FAIL("decoded a foreign version");
    } catch (const SchemaError& e) {
        std::string msg = e.what();
        CHECK(msg.find("schema version 99") != std::string::npos);
        CHECK(msg.find("speaks version " + std::to_string(schema_version)) != std::string::npos);
    }
}

TEST_CASE("a message re-encoded with the same layout is the image HDF5 writes, and reads back") {
    // The second and later images of a message come from its kept layout, not from HDF5: they
    // must be byte-identical to a fresh HDF5 encode of the same content, and decode both ways.
    Message m = filled_message(dem_state(), small_dims, 5);
    auto first = m.encode();
    Message reader(dem_state());
    Message::decode_into(first.data(), first.size(), reader); // validated through HDF5
    for (int k = 0; k < 3; ++k) {
        m.step = 100 + k;
        m.time_s = 0.25 * k;
        m.f64_mut("bodies/position")[0] += 1.0;
        auto fast = m.encode();
        Message fresh = m; // a copy shares the layout; a new message of the same content does not
        Message rebuilt(dem_state());
        for (const auto& d : dem_state().datasets) {
            if (d.dtype == DType::F64)
                rebuilt.put(d.name, m.f64(d.name), m.shape(d.name));
            else if (d.dtype == DType::I64)
                rebuilt.put(d.name, m.i64(d.name), m.shape(d.name));
            else
                rebuilt.put(d.name, m.u8(d.name), m.shape(d.name));
        }
        rebuilt.step = m.step;
        rebuilt.time_s = m.time_s;
        auto slow = rebuilt.encode();
        REQUIRE(fast.size() == slow.size());
        CHECK(std::memcmp(fast.data(), slow.data(), fast.size()) == 0);
        Message::decode_into(fast.data(), fast.size(), reader); // the reader's fast path
        CHECK(reader == m);
        CHECK(Message::decode(dem_state(), fast.data(), fast.size()) == m); // and through HDF5
    }
    // A changed shape falls back to HDF5 on both sides and still round-trips.
    Message bigger = filled_message(dem_state(), {{"n_bodies", 7}, {"n_circles", 9}, {"n_walls", 2},
                                                  {"n_membrane", 3}}, 6);
    auto img = bigger.encode();
    Message::decode_into(img.data(), img.size(), reader);
    CHECK(reader == bigger);
    // A damaged header is caught: the metadata no longer matches the kept layout, so the image
    // goes through HDF5, which refuses it.
    auto bad = img;
    bad[40] = std::byte(0xff);
    bad[41] = std::byte(0xff);
    CHECK_THROWS_AS(Message::decode_into(bad.data(), bad.size(), reader), SchemaError);
}

TEST_CASE("values out of their range are refused naming the first bad element; bounds pass") {
    // check_values runs a vectorised pass first and looks for the element only when it fails:
    // both must agree on every range kind, at the bounds and just past them.
    for (const auto* spec : all_messages())
        for (const auto& d : spec->datasets) {
            if (d.dtype != DType::F64)
                continue;
            const Message clean = filled_message(*spec, small_dims, 7);
            const size_t n = clean.f64(d.name).size();
            if (n < 3)
                continue;
            const double big = 1e300;
            std::vector<double> good, bad{NAN, INFINITY, -INFINITY};
            switch (d.range.kind) {
            case ValueRange::Kind::Positive:
                good = {1e-300};
                bad.insert(bad.end(), {0.0, -1e-300});
                break;
            case ValueRange::Kind::UnitInterval:
                good = {0.0, 1.0};
                bad.insert(bad.end(), {-1e-300, std::nextafter(1.0, 2.0)});
                break;
            default: good = {-1.0, 0.0}; break;
            }
            if (d.range.max_abs > 0) {
                if (d.range.kind == ValueRange::Kind::Any)
                    good.insert(good.end(), {d.range.max_abs, -d.range.max_abs});
                bad.push_back(std::nextafter(d.range.max_abs, big));
            } else if (d.range.kind == ValueRange::Kind::Any) {
                good.insert(good.end(), {big, -big});
            }
            for (double v : good) {
                Message m = clean;
                m.f64_mut(d.name)[n / 2] = v;
                INFO(spec->name << " " << d.name << " = " << v);
                CHECK_NOTHROW(check_values(m));
            }
            for (double v : bad) {
                Message m = clean;
                m.f64_mut(d.name)[n / 2] = v;
                m.f64_mut(d.name)[n - 1] = v; // a later bad element is not the one named
                INFO(spec->name << " " << d.name << " = " << v);
                try {
                    check_values(m);
                    FAIL("accepted");
                } catch (const SchemaError& e) {
                    const std::string what = e.what();
                    CHECK(what.find("'" + d.name + "' element " + std::to_string(n / 2) + " ") !=
                          std::string::npos);
                }
            }
        }
}
