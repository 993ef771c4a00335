"""The published numbers of thesis Tables 4.3-4.19 (H. Liu, MIT 2011), transcribed from the text.

Values are as printed: errors in cm and degrees, success rates in percent,
lengths in pushes; a "+-" value is a (value, plus_minus) pair. The printed
+- values look like variances rather than standard deviations (for example
Table 4.18 cotton: 1.0000 +- 0.0000 over 10 trials with whole-cm errors), so
they are shown as printed and labelled "+- (as printed)". Garbled cells in the
text were restored from the neighbouring tables: Table 4.14's rows read
paper 36 / acrylic 33 / cotton 34 / rubber 27 (they sum to Table 4.11's 130).
"""

from __future__ import annotations

# Accuracy (4.4.1): group -> (trials, pushes, abs x cm, abs y cm, abs theta deg)
TABLE_4_3 = {
    "overall": {"trials": 152, "pushes": 881, "abs_x": (0.8756, 0.0010), "abs_y": (0.6811, 0.0030),
                "abs_theta": (4.7630, 0.1461), "mean_x": (0.8494, 0.0018), "mean_y": (-0.2292, 0.0048),
                "mean_theta": (-2.3549, 0.4107)},
}
TABLE_4_4 = {
    "sampling": {"trials": 65, "pushes": 396, "abs_x": (0.9410, 0.0004), "abs_y": (0.7248, 0.0039),
                 "abs_theta": (5.0363, 0.1646)},
    "mean": {"trials": 87, "pushes": 485, "abs_x": (0.8221, 0.0015), "abs_y": (0.6454, 0.0023),
             "abs_theta": (4.5398, 0.1311)},
}
TABLE_4_5 = {
    "distance": {"trials": 85, "pushes": 491, "abs_x": (0.8953, 0.0011), "abs_y": (0.7328, 0.0029),
                 "abs_theta": (4.9313, 0.1489)},
    "safety": {"trials": 67, "pushes": 390, "abs_x": (0.8507, 0.0008), "abs_y": (0.6160, 0.0032),
               "abs_theta": (4.5511, 0.1427)},
}
TABLE_4_6 = {
    "paper": {"trials": 38, "pushes": 221, "abs_x": (0.8510, 0.0003), "abs_y": (0.6739, 0.0019),
              "abs_theta": (4.2156, 0.1411)},
    "acrylic": {"trials": 43, "pushes": 244, "abs_x": (1.0085, 0.0020), "abs_y": (0.6789, 0.0027),
                "abs_theta": (5.5678, 0.2153)},
    "cotton": {"trials": 40, "pushes": 232, "abs_x": (0.8433, 0.0005), "abs_y": (0.7461, 0.0041),
               "abs_theta": (4.7978, 0.1016)},
    "rubber": {"trials": 31, "pushes": 184, "abs_x": (0.7694, 0.0011), "abs_y": (0.6107, 0.0037),
               "abs_theta": (4.3094, 0.1166)},
}

# Success rate (4.4.2): group -> (trials, n <= 0.03, % , n <= 0.05, %)
TABLE_4_7 = {"overall": (152, 75, 49.34, 112, 73.68)}
TABLE_4_8 = {"sampling": (65, 34, 52.31, 50, 76.92), "mean": (87, 41, 47.13, 62, 71.26)}
TABLE_4_9 = {"distance": (85, 33, 38.82, 58, 68.24), "safety": (67, 42, 62.69, 54, 80.60)}
TABLE_4_10 = {"paper": (38, 20, 52.63, 31, 81.58), "acrylic": (44, 14, 31.82, 28, 63.64),
              "cotton": (40, 22, 55.00, 30, 75.00), "rubber": (31, 19, 61.29, 23, 74.19)}

# Experiment length (4.4.3), machine-terminated trials: group -> (trials, (length, +-))
TABLE_4_11 = {"overall": (130, (6.1615, 0.4776))}
TABLE_4_12 = {"sampling": (59, (6.3220, 0.4635)), "mean": (71, (6.0282, 0.4563))}
TABLE_4_13 = {"distance": (71, (6.1831, 0.4660)), "safety": (59, (6.1356, 0.4985))}
TABLE_4_14 = {"paper": (36, (6.0000, 0.5143)), "acrylic": (33, (6.3636, 0.6761)),
              "cotton": (34, (6.0882, 0.3253)), "rubber": (27, (6.2222, 0.3333))}

# Push cost with the safety cost (4.4.4): group -> (trials, pushes, cost)
TABLE_4_15 = {"overall": (67, 390, 0.2794)}
TABLE_4_16 = {"sampling": (34, 205, 0.2467), "mean": (33, 185, 0.3157)}
# Time outside the safe zone: group -> (trials, trials with an observation outside, mean observations outside)
TABLE_4_17 = {"sampling": (34, 20, 1.55), "mean": (33, 22, 2.05)}

# Baseline (4.4.5): group -> (trials, abs x cm (value, +-), abs y cm (value, +-))
TABLE_4_18 = {
    "overall": (40, (1.2250, 0.0161), (2.6250, 0.0055)),
    "paper": (10, (1.8000, 0.0640), (2.7000, 0.0023)),
    "acrylic": (10, (1.1000, 0.0010), (3.1000, 0.0054)),
    "cotton": (10, (1.0000, 0.0000), (3.0000, 0.0000)),
    "rubber": (10, (1.0000, 0.0000), (1.7000, 0.0023)),
}
# group -> (trials, n <= 0.03, %, n <= 0.05, %)
TABLE_4_19 = {
    "overall (with physics)": (152, 75, 49.34, 112, 73.68),
    "overall (baseline)": (40, 14, 35.00, 38, 95.00),
    "paper": (10, 3, 30.00, 9, 90.00),
    "acrylic": (10, 1, 10.00, 9, 90.00),
    "cotton": (10, 0, 0.00, 10, 100.00),
    "rubber": (10, 10, 100.00, 10, 100.00),
}

TITLES = {
    "4.3": "Overall push error",
    "4.4": "Push error of different sampling methods",
    "4.5": "Push error of different cost functions",
    "4.6": "Push error of different materials",
    "4.7": "Overall experiment success rate",
    "4.8": "Experiment success rate of different sampling methods",
    "4.9": "Experiment success rate of different cost functions",
    "4.10": "Experiment success rate of different materials",
    "4.11": "Overall average experiment length",
    "4.12": "Average experiment length of different sampling methods",
    "4.13": "Average experiment length of different cost functions",
    "4.14": "Average experiment length of different materials",
    "4.15": "Overall average push cost (safety cost)",
    "4.16": "Average push cost of different sampling methods (safety cost)",
    "4.17": "Average time outside the safe zone (safety cost)",
    "4.18": "Baseline push error",
    "4.19": "Baseline experiment success rate",
}
