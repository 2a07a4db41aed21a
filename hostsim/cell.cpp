// hostsim/cell.cpp - cell defaults and data/cell.json reader (see cell.h).
#include "cell.h"

#include <cjson/cJSON.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace hostsim {

CellConfig default_cell()
{
    CellConfig c;
    c.T_W_B.translation() = Eigen::Vector3d(0.0, 0.0, 0.75);
    // Table 1.2 m (x) by 0.8 m (y), top at z = 0.75 m; the base sits 0.4 m from its -x
    // and -y edges, the person stands beyond the -y edge (y < -0.4 m).
    c.table_center_W = Eigen::Vector3d(0.2, 0.0, 0.375);
    c.table_size = Eigen::Vector3d(1.2, 0.8, 0.75);
    return c;
}

bool check_radii(const MannequinRadii &r, std::string *err)
{
    const struct {
        const char *name;
        double v, fw;
    } parts[] = {{"upper_arm", r.upper_arm, kFirmwareRadiusUpperArm},
                 {"forearm", r.forearm, kFirmwareRadiusForearm},
                 {"torso", r.torso, kFirmwareRadiusTorso},
                 {"head", r.head, kFirmwareRadiusHead}};
    for (const auto &p : parts) {
        if (!(p.v > 0.0) || !(p.v <= p.fw)) {
            std::ostringstream os;
            os << "mannequin radius " << p.name << " = " << p.v << " m must be in (0, " << p.fw
               << "] (the firmware's conservative radius, so its distance stays conservative)";
            *err = os.str();
            return false;
        }
    }
    return true;
}

namespace {

bool read_vec3(const cJSON *obj, const char *key, Eigen::Vector3d *v, std::string *err)
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != 3) {
        *err = std::string("\"") + key + "\" must be an array of 3 numbers";
        return false;
    }
    for (int i = 0; i < 3; i++) {
        const cJSON *x = cJSON_GetArrayItem(a, i);
        if (!cJSON_IsNumber(x) || !std::isfinite(x->valuedouble)) {
            *err = std::string("\"") + key + "\" must be an array of 3 finite numbers";
            return false;
        }
        (*v)[i] = x->valuedouble;
    }
    return true;
}

bool read_num(const cJSON *obj, const char *key, double *v, std::string *err)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!cJSON_IsNumber(x) || !std::isfinite(x->valuedouble)) {
        *err = std::string("\"") + key + "\" must be a finite number";
        return false;
    }
    *v = x->valuedouble;
    return true;
}

bool only_keys(const cJSON *obj, const std::set<std::string> &allowed, const char *what, std::string *err)
{
    if (!cJSON_IsObject(obj)) {
        *err = std::string(what) + " must be an object";
        return false;
    }
    for (const cJSON *it = obj->child; it != nullptr; it = it->next) {
        if (allowed.count(it->string) == 0u) {
            *err = std::string(what) + ": unknown key \"" + it->string + "\"";
            return false;
        }
    }
    for (const std::string &k : allowed) {
        if (k != "comment" && cJSON_GetObjectItemCaseSensitive(obj, k.c_str()) == nullptr) {
            *err = std::string(what) + ": missing key \"" + k + "\"";
            return false;
        }
    }
    return true;
}

bool read_cell(const cJSON *root, CellConfig *c, std::string *err)
{
    if (!only_keys(root, {"comment", "T_W_B", "table", "gravity", "mannequin_radii", "person_side"}, "cell", err)) {
        return false;
    }
    const cJSON *tb = cJSON_GetObjectItemCaseSensitive(root, "T_W_B");
    Eigen::Vector3d p, rpy;
    if (!only_keys(tb, {"p", "rpy"}, "T_W_B", err) || !read_vec3(tb, "p", &p, err) || !read_vec3(tb, "rpy", &rpy, err)) {
        return false;
    }
    c->T_W_B = Eigen::Isometry3d::Identity();
    c->T_W_B.translation() = p;
    // URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll).
    c->T_W_B.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
    const cJSON *table = cJSON_GetObjectItemCaseSensitive(root, "table");
    if (!only_keys(table, {"center", "size"}, "table", err) || !read_vec3(table, "center", &c->table_center_W, err) ||
        !read_vec3(table, "size", &c->table_size, err) || !read_vec3(root, "gravity", &c->gravity_W, err)) {
        return false;
    }
    if (!(c->table_size.minCoeff() > 0.0)) {
        *err = "table size must be positive";
        return false;
    }
    const cJSON *r = cJSON_GetObjectItemCaseSensitive(root, "mannequin_radii");
    if (!only_keys(r, {"upper_arm", "forearm", "torso", "head"}, "mannequin_radii", err) ||
        !read_num(r, "upper_arm", &c->radii.upper_arm, err) || !read_num(r, "forearm", &c->radii.forearm, err) ||
        !read_num(r, "torso", &c->radii.torso, err) || !read_num(r, "head", &c->radii.head, err)) {
        return false;
    }
    const cJSON *side = cJSON_GetObjectItemCaseSensitive(root, "person_side");
    if (!cJSON_IsString(side) || std::string(side->valuestring) != "-y") {
        *err = "\"person_side\" must be \"-y\" (docs/DESIGN.md §12.5)";
        return false;
    }
    return check_radii(c->radii, err);
}

} // namespace

bool load_cell_json(const std::string &path, CellConfig *out, std::string *err)
{
    std::ifstream in(path);
    if (!in) {
        *err = path + ": cannot open cell file";
        return false;
    }
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    const char *end = nullptr;
    cJSON *root = cJSON_ParseWithOpts(text.c_str(), &end, 1);
    if (root == nullptr) {
        int line = 1;
        const char *stop = (end != nullptr) ? end : cJSON_GetErrorPtr();
        for (const char *q = text.c_str(); stop != nullptr && q < stop && *q != '\0'; q++) {
            line += (*q == '\n') ? 1 : 0;
        }
        *err = path + ":" + std::to_string(line) + ": not valid JSON";
        return false;
    }
    CellConfig c = default_cell();
    const bool ok = read_cell(root, &c, err);
    cJSON_Delete(root);
    if (!ok) {
        *err = path + ": " + *err;
        return false;
    }
    *out = c;
    return true;
}

} // namespace hostsim
