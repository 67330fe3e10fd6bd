#!/usr/bin/env python3
"""Writes the malformed inputs in this folder: one subfolder per importer (its name as in
`segue plugins`), each file a way a real file goes wrong. Run from this folder; the files are
committed, so this only documents (and regenerates) them."""
import os
import struct


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


row = lambda index, n=60, value="0.5": " ".join([str(index)] + [value] * n)
# utkinect: frame index + 20 joints x y z per row
write("utkinect/truncated_row.txt", row(10) + "\n" + row(14, 30) + "\n")
write("utkinect/extra_numbers.txt", row(10, 61) + "\n")
write("utkinect/nan.txt", row(10, 59) + " nan\n")
write("utkinect/huge_index.txt", row("1e30") + "\n")
write("utkinect/backwards.txt", row(10) + "\n" + row(6) + "\n")
write("utkinect/garbage.txt", bytes(range(256)) * 4)
write("utkinect/empty.txt", "")

# msr_action3d: one "x y z c" line per joint, 20 lines a frame
msr = lambda lines, bad_line=None, text="": "".join(
    (text if i == bad_line else "-0.19 0.41 2.58 1.000000") + "\n" for i in range(1, lines + 1))
write("msr_action3d/truncated_skeleton3D.txt", msr(25))
write("msr_action3d/word_skeleton3D.txt", msr(20, 7, "-0.19 abc 2.58 1"))
write("msr_action3d/nan_skeleton3D.txt", msr(40, 23, "nan 0.41 2.58 1"))
write("msr_action3d/infinite_skeleton3D.txt", msr(20, 3, "-0.19 0.41 1e999 1"))
write("msr_action3d/three_values_skeleton3D.txt", msr(20, 3, "-0.19 0.41 2.58"))
write("msr_action3d/five_values_skeleton3D.txt", msr(20, 20, "-0.19 0.41 2.58 1 0"))
write("msr_action3d/bad_confidence_skeleton3D.txt", msr(20, 5, "-0.19 0.41 2.58 2"))
write("msr_action3d/garbage_skeleton3D.txt", bytes(range(256)) * 4)
write("msr_action3d/empty_skeleton3D.txt", "")

joint = "0.1 0.2 2.0 250 200 900 500 1 0 0 0 2"
body = lambda joints=25, state="2": "\n".join(
    ["72057594037931101 0 1 1 1 1 0", "0.01 -0.02 2", str(joints)] + [joint[:-1] + state] * joints)
write("ntu_skeleton/truncated.skeleton", "2\n1\n" + body()[:200])
write("ntu_skeleton/huge_frame_count.skeleton", "99999999999\n1\n" + body() + "\n")
write("ntu_skeleton/huge_body_count.skeleton", "1\n4000000\n" + body() + "\n")
write("ntu_skeleton/wrong_joint_count.skeleton", "1\n1\n" + body(26) + "\n")
write("ntu_skeleton/bad_state.skeleton", "1\n1\n" + body(25, "7") + "\n")
write("ntu_skeleton/nan.skeleton", "1\n1\n" + body().replace("0.1 0.2", "nan 0.2", 1) + "\n")
write("ntu_skeleton/negative_frames.skeleton", "-3\n")
write("ntu_skeleton/garbage.skeleton", b"\x00\xff" * 300)
write("ntu_skeleton/trailing_text.skeleton", "1\n0\nextra\n")

header = "time,Head_X,Head_Y,Head_Z,Head_State\n"
write("kinect_csv/wrong_cell_count.csv", header + "0,0.1,0.2,2,Tracked\n0.03,0.1,0.2\n")
write("kinect_csv/nan.csv", header + "0,nan,0.2,2,Tracked\n")
write("kinect_csv/bad_state.csv", header + "0,0.1,0.2,2,Maybe\n")
write("kinect_csv/time_backwards.csv", header + "1,0.1,0.2,2,2\n0.5,0.1,0.2,2,2\n")
write("kinect_csv/no_rows.csv", header)
write("kinect_csv/no_joint_columns.csv", "a,b,c\n1,2,3\n")

write("column_csv/nan.csv", "t,hx,hy,hz\n0,1,inf,3\n")
write("column_csv/nan.joints", "joint_set kinect_v1\njoint Head hx hy hz\n")
write("column_csv/missing_column.csv", "t,hx,hy\n0,1,2\n")
write("column_csv/missing_column.joints", "joint Head hx hy hz\n")
write("column_csv/unknown_keyword.csv", "t,hx,hy,hz\n0,1,2,3\n")
write("column_csv/unknown_keyword.joints", "joint_set kinect_v1\nrotate 90\n")
write("column_csv/unknown_joint.csv", "t,hx,hy,hz\n0,1,2,3\n")
write("column_csv/unknown_joint.joints", "joint_set kinect_v1\njoint Nose hx hy hz\n")
write("column_csv/negative_units.csv", "t,hx,hy,hz\n0,1,2,3\n")
write("column_csv/negative_units.joints", "units -1\njoint Head hx hy hz\n")
# A rate no recording has: accepted, it would size loop searches and walks beyond memory.
write("column_csv/absurd_fps.csv", "hx,hy,hz\n1,2,3\n")
write("column_csv/absurd_fps.joints", "fps 1e308\njoint Head hx hy hz\n")

write("raw_depth/short.raw", b"\x00" * 1000)
write("raw_depth/empty.raw", b"")

write("point_cloud/truncated_binary.pcd",
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      "WIDTH 640\nHEIGHT 480\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 307200\nDATA binary\n" + "\0" * 100)
write("point_cloud/huge_points.pcd",
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4000000000\n"
      "HEIGHT 1\nPOINTS 4000000000\nDATA ascii\n1 2 3\n")
write("point_cloud/garbage.pcd", bytes(range(256)) * 8)
write("point_cloud/no_points.pcd",
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
      "POINTS 0\nDATA ascii\n")
write("point_cloud/rgb_one_byte.pcd",
      "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 1\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\n"
      "HEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 1 7\n0 0 2 9\n")
# PCL's reader crashes on this body (found by the point-cloud fuzzer): a header word among rows.
write("point_cloud/word_in_ascii_data.pcd",
      "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 1\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\n"
      "HEIGHT 1\nPOINTS 2\nDATA ascii\nCOLUMNS\n0$ 0: 2 9\n")
write("point_cloud/truncated.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n" + "\0" * 20)
write("point_cloud/bad_header.ply", "ply\nformat ascii 1.0\nelement vertex -5\nend_header\n")

hierarchy = ("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
             "Zrotation Yrotation Xrotation\n JOINT Leg\n {\n  OFFSET 0 -40 0\n  CHANNELS 3 "
             "Zrotation Yrotation Xrotation\n  End Site\n  {\n   OFFSET 0 -40 0\n  }\n }\n}\n")
motion = lambda frames, values, time="0.0333": f"MOTION\nFrames: {frames}\nFrame Time: {time}\n{values}\n"
write("bvh/truncated_hierarchy.bvh", hierarchy[:90])
write("bvh/truncated_motion.bvh", hierarchy + motion(3, "0 0 0 0 0 0 0 0 0\n0 0 0"))
write("bvh/huge_frame_count.bvh", hierarchy + motion(10**15, "0 0 0 0 0 0 0 0 0"))
write("bvh/nan.bvh", hierarchy + motion(1, "0 0 0 0 nan 0 0 0 0"))
write("bvh/bad_channel.bvh", hierarchy.replace("Xrotation\n JOINT", "Wrotation\n JOINT"))
write("bvh/seven_channels.bvh", hierarchy.replace("CHANNELS 6", "CHANNELS 7"))
write("bvh/zero_frame_time.bvh", hierarchy + motion(1, "0 0 0 0 0 0 0 0 0", "0"))
write("bvh/absurd_frame_time.bvh", hierarchy + motion(1, "0 0 0 0 0 0 0 0 0", "1e-308"))
write("bvh/extra_values.bvh", hierarchy + motion(1, "0 0 0 0 0 0 0 0 0 0"))
write("bvh/garbage.bvh", b"\x7fELF" + bytes(300))
write("bvh/infinite_offset.bvh", hierarchy.replace("OFFSET 0 -40 0\n  CHANNELS", "OFFSET 0 1e999 0\n  CHANNELS"))


def record(kind, node, fields=b"", payload=b""):
    return struct.pack("<IIIIIQ", 0x0052494E, kind, node, 28 + len(fields), len(payload), 0) + fields + payload


def oni_string(text):
    data = text.encode() + b"\0"
    return struct.pack("<I", len(data)) + data


oni_header = b"NI10" + struct.pack("<BBHIQI", 1, 0, 1, 0, 0, 1)
node = record(0x0D, 1, oni_string("Depth") + struct.pack("<I", 2) + b"16zT" + struct.pack("<IQQQ", 1, 0, 0, 0))
mode = record(0x06, 1, oni_string("xnMapOutputMode") + struct.pack("<IIII", 12, 4, 2, 30))
frame = lambda payload: record(0x0A, 1, struct.pack("<QI", 0, 1), payload)
write("oni/short_header.oni", b"NI1")
write("oni/garbage.oni", b"NI10" + bytes(range(256)) * 2)
write("oni/huge_record.oni", oni_header + struct.pack("<IIIIIQ", 0x0052494E, 0x0A, 1, 40, 2**31, 0))
write("oni/no_depth.oni", oni_header + record(0x0B, 0))
write("oni/no_resolution.oni", oni_header + node + frame(b"\1\0\0\0\1\0"))
# 8 pixels wanted; the table has 1 entry and the data refers to entry 5.
write("oni/index_outside_table.oni", oni_header + node + mode + frame(b"\1\0\xe8\3\5\0"))
write("oni/too_few_pixels.oni", oni_header + node + mode + frame(b"\1\0\xe8\3\0\0"))
write("oni/truncated_table.oni", oni_header + node + mode + frame(b"\x40\0\xe8\3"))
# A good 4 x 2 depth stream (table {1000}, index 0, a run of 6, one more) beside a bad colour
# stream (node 2): the colour frames fail when read.
depth_ok = oni_header + node + mode + frame(b"\1\0\xe8\3\0\0\xe3\x6d")
colour_node = lambda codec: record(0x0D, 2, oni_string("Image") + struct.pack("<I", 3) + codec + struct.pack("<IQQQ", 1, 0, 0, 0))
colour_mode = record(0x06, 2, oni_string("xnMapOutputMode") + struct.pack("<IIII", 12, 4, 2, 30))
colour_format = lambda value: record(0x03, 2, oni_string("oniPixelFormat") + struct.pack("<IQ", 8, value))
colour_frame = lambda payload: record(0x0A, 2, struct.pack("<QI", 0, 1), payload)
write("oni/colour_garbage_jpeg.oni", depth_ok + colour_node(b"JPEG") + colour_mode + colour_format(200) + colour_frame(b"\xff\xd8 not a JPEG"))
write("oni/colour_short_frame.oni", depth_ok + colour_node(b"NONE") + colour_mode + colour_format(200) + colour_frame(bytes(10)))
write("oni/colour_unknown_pixel_format.oni", depth_ok + colour_node(b"NONE") + colour_mode + colour_format(203) + colour_frame(bytes(16)))
write("oni/colour_no_resolution.oni", depth_ok + colour_node(b"NONE") + colour_format(200) + colour_frame(bytes(24)))

msrc = lambda n, value="0.5": " ".join(["1000"] + [value] * n)
write("msrc12/truncated_row.csv", msrc(80) + "\r\n" + msrc(40) + "\r\n")
write("msrc12/nan.csv", msrc(79) + " nan\r\n")
write("msrc12/garbage.csv", bytes(range(256)) * 4)
write("msrc12/empty.csv", "")
