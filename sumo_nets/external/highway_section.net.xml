<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-17T14:05:14.128366+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <osm-files value="highway_section.osm"/>
    </input>

    <output>
        <output-file value="highway_section.net.xml"/>
        <output.street-names value="true"/>
        <output.original-names value="true"/>
    </output>

    <projection>
        <proj.utm value="true"/>
    </projection>

    <processing>
        <geometry.remove value="true"/>
        <roundabouts.guess value="true"/>
    </processing>

    <tls_building>
        <tls.discard-simple value="true"/>
        <tls.join value="true"/>
    </tls_building>

    <ramp_guessing>
        <ramps.guess value="true"/>
    </ramp_guessing>

    <edge_removal>
        <keep-edges.by-vclass value="passenger"/>
        <remove-edges.isolated value="true"/>
    </edge_removal>

    <junctions>
        <junctions.join value="true"/>
    </junctions>

    <formats>
        <osm.lane-access value="true"/>
    </formats>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="-696884.37,-5353274.33" convBoundary="0.00,0.00,2186.77,1165.46" origBoundary="11.655000,48.302000,11.685005,48.311790" projParameter="+proj=utm +zone=32 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>

    <type id="highway.motorway" priority="14" numLanes="2" speed="39.44" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>
    <type id="highway.motorway_link" priority="9" numLanes="1" speed="22.22" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>
    <type id="highway.primary" priority="12" numLanes="2" speed="27.78" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" oneway="0"/>

    <edge id=":410000001-AddedOffRampNode_0" function="internal">
        <lane id=":410000001-AddedOffRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="8.27" shape="494.09,234.75 496.35,235.85 498.24,235.92 500.13,235.98 502.39,237.09"/>
        <lane id=":410000001-AddedOffRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="8.27" shape="494.09,234.75 500.44,239.62"/>
        <lane id=":410000001-AddedOffRampNode_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="8.27" shape="492.14,237.29 498.49,242.16"/>
    </edge>
    <edge id=":4100000014_0" function="internal">
        <lane id=":4100000014_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.77" length="2.93" shape="575.21,297.68 577.47,299.54"/>
    </edge>
    <edge id=":4100000014_1" function="internal">
        <lane id=":4100000014_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="3.02" shape="573.16,300.13 575.45,302.06"/>
        <lane id=":4100000014_1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="3.02" shape="571.10,302.59 573.44,304.55"/>
    </edge>
    <edge id=":4100000015_0" function="internal">
        <lane id=":4100000015_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.77" length="3.00" shape="1157.46,786.10 1159.74,788.05"/>
    </edge>
    <edge id=":4100000015_1" function="internal">
        <lane id=":4100000015_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="3.00" shape="1155.39,788.58 1157.68,790.51"/>
        <lane id=":4100000015_1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="3.00" shape="1153.33,791.03 1155.63,792.96"/>
    </edge>
    <edge id=":410000003-AddedOnRampNode_0" function="internal">
        <lane id=":410000003-AddedOnRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="8.00" shape="1230.37,850.76 1236.76,855.58"/>
        <lane id=":410000003-AddedOnRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="8.00" shape="1228.44,853.32 1234.83,858.13"/>
    </edge>
    <edge id=":4100000056_0" function="internal">
        <lane id=":4100000056_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="6.51" length="9.03" shape="916.99,486.32 915.68,488.42 915.36,490.44 916.02,492.36 917.68,494.21"/>
    </edge>
    <edge id=":4100000056_1" function="internal">
        <lane id=":4100000056_1_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="11.20" shape="916.99,486.32 909.79,494.90"/>
    </edge>
    <edge id=":4100000056_2" function="internal">
        <lane id=":4100000056_2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="1.44" shape="916.99,486.32 915.60,486.72"/>
    </edge>
    <edge id=":4100000056_9" function="internal">
        <lane id=":4100000056_9_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="3.23" shape="915.60,486.72 914.73,486.52 914.38,485.69 914.53,484.26"/>
    </edge>
    <edge id=":4100000056_3" function="internal">
        <lane id=":4100000056_3_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="6.51" length="9.03" shape="906.64,484.95 908.75,486.26 910.76,486.58 912.69,485.91 914.53,484.26"/>
    </edge>
    <edge id=":4100000056_4" function="internal">
        <lane id=":4100000056_4_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="14.40" shape="906.64,484.95 917.68,494.21"/>
    </edge>
    <edge id=":4100000056_5" function="internal">
        <lane id=":4100000056_5_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="7.33" length="11.73" shape="906.64,484.95 909.37,487.69 910.80,490.27 910.94,492.67 909.79,494.90"/>
    </edge>
    <edge id=":4100000056_6" function="internal">
        <lane id=":4100000056_6_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="11.20" shape="907.34,492.84 914.53,484.26"/>
    </edge>
    <edge id=":4100000056_7" function="internal">
        <lane id=":4100000056_7_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="7.33" length="2.51" shape="907.34,492.84 909.33,491.32"/>
    </edge>
    <edge id=":4100000056_8" function="internal">
        <lane id=":4100000056_8_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="1.44" shape="907.34,492.84 908.72,492.44"/>
    </edge>
    <edge id=":4100000056_10" function="internal">
        <lane id=":4100000056_10_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="7.33" length="9.21" shape="909.33,491.32 911.72,491.04 914.50,492.00 917.68,494.21"/>
    </edge>
    <edge id=":4100000056_11" function="internal">
        <lane id=":4100000056_11_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="3.23" shape="908.72,492.44 909.59,492.64 909.94,493.47 909.79,494.90"/>
    </edge>
    <edge id=":4100000070_0" function="internal">
        <lane id=":4100000070_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="4.67" shape="1248.80,85.79 1250.19,85.39 1251.06,85.59 1251.41,86.41 1251.26,87.85"/>
    </edge>
    <edge id=":4100000073_0" function="internal">
        <lane id=":4100000073_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="4.67" shape="480.05,1007.28 478.66,1007.68 477.79,1007.48 477.44,1006.66 477.59,1005.22"/>
    </edge>

    <edge id="-410000006#0" from="4100000056" to="4100000070" name="Freisinger Straße" priority="12" type="highway.primary">
        <lane id="-410000006#0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="520.11" shape="914.53,484.26 1248.80,85.79">
            <param key="origId" value="410000006"/>
        </lane>
    </edge>
    <edge id="-410000008" from="4100000073" to="4100000056" name="Freisinger Straße" priority="12" type="highway.primary" shape="478.82,1006.25 845.11,569.51 883.67,523.54 912.16,489.58">
        <lane id="-410000008_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="668.74" shape="477.59,1005.22 843.88,568.48 882.44,522.51 907.34,492.84">
            <param key="origId" value="410000008 410000007 410000006"/>
        </lane>
    </edge>
    <edge id="410000001" from="4100000001" to="410000001-AddedOffRampNode" priority="14" type="highway.motorway" spreadType="center" shape="0.00,0.00 278.21,112.31 301.90,122.28 325.30,132.91 348.39,144.21 371.15,156.17 393.55,168.76 415.59,182.00 437.24,195.86 458.48,210.33 479.30,225.41 496.29,238.46">
        <lane id="410000001_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="548.79" shape="0.60,-1.48 278.82,110.83 302.54,120.81 325.98,131.46 349.11,142.78 371.91,154.76 394.35,167.38 416.43,180.64 438.12,194.52 459.40,209.02 480.26,224.13 494.09,234.75">
            <param key="origId" value="410000001"/>
        </lane>
        <lane id="410000001_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="548.79" shape="-0.60,1.48 277.60,113.79 301.26,123.75 324.62,134.36 347.67,145.64 370.39,157.58 392.75,170.14 414.75,183.36 436.36,197.20 457.56,211.64 478.34,226.69 492.14,237.29">
            <param key="origId" value="410000001"/>
        </lane>
        <param key="ref" value="A 92"/>
    </edge>
    <edge id="410000001-AddedOffRampEdge" from="410000001-AddedOffRampNode" to="4100000014" priority="14" type="highway.motorway" spreadType="center" shape="497.26,237.19 500.67,239.80 520.63,256.06 574.28,301.07">
        <lane id="410000001-AddedOffRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="94.61" shape="502.39,237.09 502.66,237.29 522.67,253.59 575.21,297.68">
            <param key="origId" value="410000001"/>
        </lane>
        <lane id="410000001-AddedOffRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="94.61" shape="500.44,239.62 500.67,239.80 520.63,256.06 573.16,300.13">
            <param key="origId" value="410000001"/>
        </lane>
        <lane id="410000001-AddedOffRampEdge_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="94.61" shape="498.49,242.16 498.69,242.32 518.59,258.52 571.10,302.59">
            <param key="origId" value="410000001"/>
        </lane>
        <param key="ref" value="A 92"/>
    </edge>
    <edge id="410000002" from="4100000014" to="4100000015" priority="14" type="highway.motorway" spreadType="center">
        <lane id="410000002_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="756.96" shape="575.45,302.06 1155.39,788.58">
            <param key="origId" value="410000002"/>
        </lane>
        <lane id="410000002_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="756.96" shape="573.44,304.55 1153.33,791.03">
            <param key="origId" value="410000002"/>
        </lane>
        <param key="ref" value="A 92"/>
    </edge>
    <edge id="410000003" from="410000003-AddedOnRampNode" to="4100000042" priority="14" type="highway.motorway" spreadType="center" shape="1232.60,854.45 1244.87,863.69 1263.46,876.70 1282.49,889.06 1301.93,900.74 1321.77,911.75 1341.99,922.04 1362.55,931.63 1383.44,940.49 1404.61,948.63 1426.07,956.01 1447.76,962.64 1469.68,968.51 1491.78,973.62 1514.05,977.95 1760.23,1021.37 1787.67,1026.53 1814.98,1032.34 1842.15,1038.78 1869.16,1045.85 1896.00,1053.55 1922.66,1061.87 1949.11,1070.81 1975.35,1080.36 2001.36,1090.53 2186.77,1165.46">
        <lane id="410000003_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="1007.56" shape="1236.76,855.58 1245.81,862.40 1264.35,875.37 1283.34,887.70 1302.73,899.35 1322.52,910.34 1342.69,920.60 1363.20,930.17 1384.04,939.01 1405.16,947.13 1426.56,954.49 1448.20,961.10 1470.07,966.96 1492.11,972.05 1514.34,976.38 1760.52,1019.80 1787.98,1024.96 1815.33,1030.78 1842.54,1037.23 1869.58,1044.31 1896.46,1052.02 1923.15,1060.35 1949.64,1069.30 1975.92,1078.86 2001.95,1089.04 2187.37,1163.98">
            <param key="origId" value="410000003"/>
        </lane>
        <lane id="410000003_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="1007.56" shape="1234.83,858.13 1243.93,864.98 1262.57,878.03 1281.64,890.42 1301.13,902.13 1321.02,913.16 1341.29,923.48 1361.90,933.09 1382.84,941.97 1404.06,950.13 1425.58,957.53 1447.32,964.18 1469.29,970.06 1491.45,975.19 1513.76,979.52 1759.94,1022.94 1787.36,1028.10 1814.63,1033.90 1841.76,1040.33 1868.74,1047.39 1895.54,1055.08 1922.17,1063.39 1948.58,1072.32 1974.78,1081.86 2000.77,1092.02 2186.17,1166.94">
            <param key="origId" value="410000003"/>
        </lane>
        <param key="ref" value="A 92"/>
    </edge>
    <edge id="410000003-AddedOnRampEdge" from="4100000015" to="410000003-AddedOnRampNode" priority="14" type="highway.motorway" spreadType="center" shape="1156.54,789.54 1210.14,834.53 1227.74,848.78 1233.56,853.17">
        <lane id="410000003-AddedOnRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="94.42" acceleration="1" shape="1159.74,788.05 1212.17,832.06 1229.71,846.26 1232.29,848.21">
            <param key="origId" value="410000003"/>
        </lane>
        <lane id="410000003-AddedOnRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="94.42" shape="1157.68,790.51 1210.14,834.53 1227.74,848.78 1230.37,850.76">
            <param key="origId" value="410000003"/>
        </lane>
        <lane id="410000003-AddedOnRampEdge_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="33.33" length="94.42" shape="1155.63,792.96 1208.10,836.99 1225.76,851.30 1228.44,853.32">
            <param key="origId" value="410000003"/>
        </lane>
        <param key="ref" value="A 92"/>
    </edge>
    <edge id="410000004" from="4100000014" to="4100000056" priority="9" type="highway.motorway_link" spreadType="center" shape="576.34,298.62 607.18,323.48 618.46,330.13 630.07,336.17 641.98,341.59 654.16,346.39 766.93,387.42 778.54,391.97 789.90,397.10 801.00,402.78 811.79,409.01 822.26,415.77 832.38,423.05 842.13,430.81 912.16,489.58">
        <lane id="410000004_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="381.99" shape="577.47,299.54 607.18,323.48 618.46,330.13 630.07,336.17 641.98,341.59 654.16,346.39 766.93,387.42 778.54,391.97 789.90,397.10 801.00,402.78 811.79,409.01 822.26,415.77 832.38,423.05 842.13,430.81 906.64,484.95">
            <param key="origId" value="410000004"/>
        </lane>
    </edge>
    <edge id="410000005" from="4100000056" to="4100000015" priority="9" type="highway.motorway_link" spreadType="center" shape="912.16,489.58 982.19,548.33 991.54,556.58 1000.47,565.28 1008.94,574.41 1016.96,583.97 1024.49,593.90 1031.51,604.20 1038.01,614.83 1098.02,718.76 1104.86,729.92 1112.27,740.71 1120.24,751.09 1128.74,761.04 1158.60,787.09">
        <lane id="410000005_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="381.95" shape="917.68,494.21 982.19,548.33 991.54,556.58 1000.47,565.28 1008.94,574.41 1016.96,583.97 1024.49,593.90 1031.51,604.20 1038.01,614.83 1098.02,718.76 1104.86,729.92 1112.27,740.71 1120.24,751.09 1128.74,761.04 1157.46,786.10">
            <param key="origId" value="410000005"/>
        </lane>
    </edge>
    <edge id="410000006#0" from="4100000070" to="4100000056" name="Freisinger Straße" priority="12" type="highway.primary">
        <lane id="410000006#0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="520.11" shape="1251.26,87.85 916.99,486.32">
            <param key="origId" value="410000006"/>
        </lane>
    </edge>
    <edge id="410000006#1" from="4100000056" to="4100000073" name="Freisinger Straße" priority="12" type="highway.primary" shape="912.16,489.58 883.67,523.54 845.11,569.51 478.82,1006.25">
        <lane id="410000006#1_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="668.74" shape="909.79,494.90 884.90,524.57 846.34,570.54 480.05,1007.28">
            <param key="origId" value="410000006 410000007 410000008"/>
        </lane>
    </edge>

    <junction id="4100000001" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="-1.20,2.97 1.20,-2.97"/>
    <junction id="410000001-AddedOffRampNode" type="priority" x="496.29" y="238.46" incLanes="410000001_0 410000001_1" intLanes=":410000001-AddedOffRampNode_0_0 :410000001-AddedOffRampNode_0_1 :410000001-AddedOffRampNode_0_2" shape="497.51,243.43 503.36,235.82 500.45,234.63 497.98,234.67 496.63,234.38 495.07,233.48 491.17,238.56">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="4100000014" type="priority" x="573.25" y="302.30" incLanes="410000001-AddedOffRampEdge_0 410000001-AddedOffRampEdge_1 410000001-AddedOffRampEdge_2" intLanes=":4100000014_0_0 :4100000014_1_0 :4100000014_1_1" shape="572.44,305.79 578.48,298.30 576.24,296.46 570.07,303.81">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="4100000015" type="priority" x="1155.51" y="790.77" incLanes="410000005_0 410000002_0 410000002_1" intLanes=":4100000015_0_0 :4100000015_1_0 :4100000015_1_1" shape="1154.60,794.18 1160.77,786.83 1158.49,784.88 1152.30,792.25">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="410000003-AddedOnRampNode" type="priority" x="1232.60" y="854.45" incLanes="410000003-AddedOnRampEdge_0 410000003-AddedOnRampEdge_1 410000003-AddedOnRampEdge_2" intLanes=":410000003-AddedOnRampNode_0_0 :410000003-AddedOnRampNode_0_1" shape="1233.87,859.41 1237.72,854.30 1235.80,851.81 1235.18,849.42 1234.54,848.20 1233.26,846.93 1227.48,854.60">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="4100000042" type="dead_end" x="2186.77" y="1165.46" incLanes="410000003_0 410000003_1" intLanes="" shape="2187.97,1162.49 2185.57,1168.43"/>
    <junction id="4100000056" type="priority" x="912.16" y="489.58" incLanes="410000006#0_0 410000004_0 -410000008_0" intLanes=":4100000056_0_0 :4100000056_1_0 :4100000056_9_0 :4100000056_3_0 :4100000056_4_0 :4100000056_5_0 :4100000056_6_0 :4100000056_10_0 :4100000056_11_0" shape="916.65,495.43 918.70,492.98 917.29,491.21 917.05,490.29 917.12,489.33 917.51,488.35 918.21,487.35 913.31,483.23 911.54,484.65 910.61,484.89 909.66,484.81 908.68,484.43 907.67,483.73 905.62,486.18 907.03,487.95 907.27,488.87 907.20,489.83 906.81,490.81 906.11,491.81 911.01,495.93 912.78,494.51 913.71,494.27 914.66,494.35 915.64,494.73">
        <request index="0" response="000000000" foes="010010000" cont="0"/>
        <request index="1" response="000000000" foes="110110000" cont="0"/>
        <request index="2" response="001001000" foes="001001000" cont="1"/>
        <request index="3" response="001000000" foes="001000100" cont="0"/>
        <request index="4" response="011000011" foes="011000011" cont="0"/>
        <request index="5" response="011000010" foes="111000010" cont="0"/>
        <request index="6" response="000000000" foes="000111100" cont="0"/>
        <request index="7" response="000000011" foes="000110011" cont="1"/>
        <request index="8" response="000100010" foes="000100010" cont="1"/>
    </junction>
    <junction id="4100000070" type="priority" x="1250.03" y="86.82" incLanes="-410000006#0_0" intLanes=":4100000070_0_0" shape="1250.03,86.82 1247.58,84.76 1250.03,86.82">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="4100000073" type="priority" x="478.82" y="1006.25" incLanes="410000006#1_0" intLanes=":4100000073_0_0" shape="478.82,1006.25 481.27,1008.31 478.82,1006.25">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>

    <junction id=":4100000056_9_0" type="internal" x="915.60" y="486.72" incLanes=":4100000056_2_0 -410000008_0 410000004_0" intLanes=":4100000056_3_0 :4100000056_6_0"/>
    <junction id=":4100000056_10_0" type="internal" x="909.33" y="491.32" incLanes=":4100000056_7_0 410000006#0_0" intLanes=":4100000056_0_0 :4100000056_1_0 :4100000056_4_0 :4100000056_5_0"/>
    <junction id=":4100000056_11_0" type="internal" x="908.72" y="492.44" incLanes=":4100000056_8_0 410000004_0 410000006#0_0" intLanes=":4100000056_1_0 :4100000056_5_0"/>

    <connection from="-410000006#0" to="410000006#0" fromLane="0" toLane="0" via=":4100000070_0_0" dir="t" state="M"/>
    <connection from="-410000008" to="-410000006#0" fromLane="0" toLane="0" via=":4100000056_6_0" dir="s" state="M"/>
    <connection from="-410000008" to="410000005" fromLane="0" toLane="0" via=":4100000056_7_0" dir="l" state="m"/>
    <connection from="-410000008" to="410000006#1" fromLane="0" toLane="0" via=":4100000056_8_0" dir="t" state="m"/>
    <connection from="410000001" to="410000001-AddedOffRampEdge" fromLane="0" toLane="0" via=":410000001-AddedOffRampNode_0_0" dir="s" state="M"/>
    <connection from="410000001" to="410000001-AddedOffRampEdge" fromLane="0" toLane="1" via=":410000001-AddedOffRampNode_0_1" dir="s" state="M"/>
    <connection from="410000001" to="410000001-AddedOffRampEdge" fromLane="1" toLane="2" via=":410000001-AddedOffRampNode_0_2" dir="s" state="M"/>
    <connection from="410000001-AddedOffRampEdge" to="410000004" fromLane="0" toLane="0" via=":4100000014_0_0" dir="s" state="M"/>
    <connection from="410000001-AddedOffRampEdge" to="410000002" fromLane="1" toLane="0" via=":4100000014_1_0" dir="s" state="M"/>
    <connection from="410000001-AddedOffRampEdge" to="410000002" fromLane="2" toLane="1" via=":4100000014_1_1" dir="s" state="M"/>
    <connection from="410000002" to="410000003-AddedOnRampEdge" fromLane="0" toLane="1" via=":4100000015_1_0" dir="s" state="M"/>
    <connection from="410000002" to="410000003-AddedOnRampEdge" fromLane="1" toLane="2" via=":4100000015_1_1" dir="s" state="M"/>
    <connection from="410000003-AddedOnRampEdge" to="410000003" fromLane="1" toLane="0" via=":410000003-AddedOnRampNode_0_0" dir="s" state="M"/>
    <connection from="410000003-AddedOnRampEdge" to="410000003" fromLane="2" toLane="1" via=":410000003-AddedOnRampNode_0_1" dir="s" state="M"/>
    <connection from="410000004" to="-410000006#0" fromLane="0" toLane="0" via=":4100000056_3_0" dir="r" state="m"/>
    <connection from="410000004" to="410000005" fromLane="0" toLane="0" via=":4100000056_4_0" dir="s" state="m"/>
    <connection from="410000004" to="410000006#1" fromLane="0" toLane="0" via=":4100000056_5_0" dir="l" state="m"/>
    <connection from="410000005" to="410000003-AddedOnRampEdge" fromLane="0" toLane="0" via=":4100000015_0_0" dir="s" state="M"/>
    <connection from="410000006#0" to="410000005" fromLane="0" toLane="0" via=":4100000056_0_0" dir="r" state="M"/>
    <connection from="410000006#0" to="410000006#1" fromLane="0" toLane="0" via=":4100000056_1_0" dir="s" state="M"/>
    <connection from="410000006#0" to="-410000006#0" fromLane="0" toLane="0" via=":4100000056_2_0" dir="t" state="m"/>
    <connection from="410000006#1" to="-410000008" fromLane="0" toLane="0" via=":4100000073_0_0" dir="t" state="M"/>

    <connection from=":410000001-AddedOffRampNode_0" to="410000001-AddedOffRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":410000001-AddedOffRampNode_0" to="410000001-AddedOffRampEdge" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":410000001-AddedOffRampNode_0" to="410000001-AddedOffRampEdge" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":4100000014_0" to="410000004" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000014_1" to="410000002" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000014_1" to="410000002" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4100000015_0" to="410000003-AddedOnRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000015_1" to="410000003-AddedOnRampEdge" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":4100000015_1" to="410000003-AddedOnRampEdge" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":410000003-AddedOnRampNode_0" to="410000003" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":410000003-AddedOnRampNode_0" to="410000003" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4100000056_0" to="410000005" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":4100000056_1" to="410000006#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000056_2" to="-410000006#0" fromLane="0" toLane="0" via=":4100000056_9_0" dir="t" state="m"/>
    <connection from=":4100000056_9" to="-410000006#0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":4100000056_3" to="-410000006#0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":4100000056_4" to="410000005" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000056_5" to="410000006#1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":4100000056_6" to="-410000006#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000056_7" to="410000005" fromLane="0" toLane="0" via=":4100000056_10_0" dir="l" state="m"/>
    <connection from=":4100000056_10" to="410000005" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":4100000056_8" to="410000006#1" fromLane="0" toLane="0" via=":4100000056_11_0" dir="t" state="m"/>
    <connection from=":4100000056_11" to="410000006#1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":4100000070_0" to="410000006#0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":4100000073_0" to="-410000008" fromLane="0" toLane="0" dir="t" state="M"/>

</net>
