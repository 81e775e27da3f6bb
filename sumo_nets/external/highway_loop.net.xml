<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-17T14:05:10.520594+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <osm-files value="highway_loop.osm"/>
    </input>

    <output>
        <output-file value="highway_loop.net.xml"/>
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

    <location netOffset="-551267.78,-5807966.14" convBoundary="0.00,0.00,1702.11,1315.46" origBoundary="9.753974,52.419472,9.779009,52.431267" projParameter="+proj=utm +zone=32 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>

    <type id="highway.motorway" priority="14" numLanes="2" speed="39.44" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>
    <type id="highway.motorway_link" priority="9" numLanes="1" speed="22.22" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>
    <type id="highway.primary" priority="12" numLanes="2" speed="27.78" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" oneway="0"/>

    <edge id=":4100000001_0" function="internal">
        <lane id=":4100000001_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="7.88" shape="1585.97,320.64 1591.19,326.72"/>
        <lane id=":4100000001_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="7.88" shape="1583.59,322.77 1588.72,328.75"/>
        <lane id=":4100000001_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="7.88" shape="1581.21,324.91 1586.25,330.78"/>
    </edge>
    <edge id=":410000001-AddedOffRampNode_0" function="internal">
        <lane id=":410000001-AddedOffRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="8.20" shape="528.64,168.23 531.11,167.75 532.66,166.67 534.21,165.59 536.67,165.11"/>
        <lane id=":410000001-AddedOffRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="8.20" shape="528.64,168.23 536.64,168.31"/>
        <lane id=":410000001-AddedOffRampNode_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="8.20" shape="528.61,171.43 536.61,171.51"/>
        <lane id=":410000001-AddedOffRampNode_0_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="8.20" shape="528.57,174.63 536.57,174.71"/>
    </edge>
    <edge id=":4100000133_0" function="internal">
        <lane id=":4100000133_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.23" length="3.23" shape="631.12,166.11 634.36,166.18"/>
    </edge>
    <edge id=":4100000133_1" function="internal">
        <lane id=":4100000133_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="3.10" shape="631.09,169.31 634.26,169.35"/>
        <lane id=":4100000133_1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="3.10" shape="631.06,172.51 634.16,172.55"/>
        <lane id=":4100000133_1_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="3.10" shape="631.02,175.71 634.05,175.75"/>
    </edge>
    <edge id=":4100000134_0" function="internal">
        <lane id=":4100000134_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="3.12" shape="1130.80,174.61 1133.92,174.65"/>
        <lane id=":4100000134_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="3.12" shape="1130.76,177.81 1133.88,177.85"/>
        <lane id=":4100000134_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="3.12" shape="1130.73,181.01 1133.85,181.05"/>
    </edge>
    <edge id=":4100000134_3" function="internal">
        <lane id=":4100000134_3_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.00" length="3.12" shape="1130.83,171.45 1133.95,171.45"/>
    </edge>
    <edge id=":4100000177_0" function="internal">
        <lane id=":4100000177_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="11.20" shape="842.75,6.41 831.55,6.29"/>
    </edge>
    <edge id=":4100000177_1" function="internal">
        <lane id=":4100000177_1_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="1.44" shape="842.75,6.41 841.56,5.60"/>
    </edge>
    <edge id=":4100000177_6" function="internal">
        <lane id=":4100000177_6_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="3.23" shape="841.56,5.60 841.17,4.79 841.58,4.00 842.79,3.21"/>
    </edge>
    <edge id=":4100000177_2" function="internal">
        <lane id=":4100000177_2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="11.20" shape="831.59,3.09 842.79,3.21"/>
    </edge>
    <edge id=":4100000177_3" function="internal">
        <lane id=":4100000177_3_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="1.44" shape="831.59,3.09 832.78,3.90"/>
    </edge>
    <edge id=":4100000177_7" function="internal">
        <lane id=":4100000177_7_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="3.23" shape="832.78,3.90 833.17,4.71 832.76,5.50 831.55,6.29"/>
    </edge>
    <edge id=":4100000177_4" function="internal">
        <lane id=":4100000177_4_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="6.51" length="9.03" shape="837.10,11.95 836.77,9.50 835.74,7.73 834.00,6.67 831.55,6.29"/>
    </edge>
    <edge id=":4100000177_5" function="internal">
        <lane id=":4100000177_5_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="7.32" length="11.72" shape="837.10,11.95 837.49,8.10 838.56,5.36 840.33,3.73 842.79,3.21"/>
    </edge>
    <edge id=":4100000178_0" function="internal">
        <lane id=":4100000178_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="6.51" length="9.03" shape="937.00,7.41 934.55,7.73 932.79,8.76 931.72,10.50 931.34,12.95"/>
    </edge>
    <edge id=":4100000178_1" function="internal">
        <lane id=":4100000178_1_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="11.20" shape="937.00,7.41 925.80,7.29"/>
    </edge>
    <edge id=":4100000178_2" function="internal">
        <lane id=":4100000178_2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="1.44" shape="937.00,7.41 935.81,6.60"/>
    </edge>
    <edge id=":4100000178_6" function="internal">
        <lane id=":4100000178_6_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="3.23" shape="935.81,6.60 935.42,5.79 935.83,5.00 937.04,4.21"/>
    </edge>
    <edge id=":4100000178_3" function="internal">
        <lane id=":4100000178_3_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="11.20" shape="925.84,4.09 937.04,4.21"/>
    </edge>
    <edge id=":4100000178_4" function="internal">
        <lane id=":4100000178_4_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="7.33" length="2.51" shape="925.84,4.09 928.28,4.67"/>
    </edge>
    <edge id=":4100000178_5" function="internal">
        <lane id=":4100000178_5_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="1.44" shape="925.84,4.09 927.03,4.90"/>
    </edge>
    <edge id=":4100000178_7" function="internal">
        <lane id=":4100000178_7_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="7.33" length="9.21" shape="928.28,4.67 930.01,6.34 931.03,9.10 931.34,12.95"/>
    </edge>
    <edge id=":4100000178_8" function="internal">
        <lane id=":4100000178_8_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="3.23" shape="927.03,4.90 927.42,5.71 927.01,6.50 925.80,7.29"/>
    </edge>
    <edge id=":4100000201_0" function="internal">
        <lane id=":4100000201_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="4.67" shape="387.33,1.60 386.14,0.79 385.75,-0.02 386.16,-0.81 387.37,-1.60"/>
    </edge>
    <edge id=":4100000202_0" function="internal">
        <lane id=":4100000202_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="3.65" length="4.67" shape="1381.27,8.94 1382.46,9.75 1382.85,10.56 1382.44,11.35 1381.23,12.14"/>
    </edge>

    <edge id="-410000006#0" from="4100000177" to="4100000201" name="Walsroder Straße" priority="12" type="highway.primary">
        <lane id="-410000006#0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="444.25" shape="831.55,6.29 387.33,1.60">
            <param key="origId" value="410000006"/>
        </lane>
    </edge>
    <edge id="-410000006#1" from="4100000178" to="4100000177" name="Walsroder Straße" priority="12" type="highway.primary">
        <lane id="-410000006#1_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="83.06" shape="925.80,7.29 842.75,6.41">
            <param key="origId" value="410000006"/>
        </lane>
    </edge>
    <edge id="-410000006#2" from="4100000202" to="4100000178" name="Walsroder Straße" priority="12" type="highway.primary">
        <lane id="-410000006#2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="444.26" shape="1381.23,12.14 937.00,7.41">
            <param key="origId" value="410000006"/>
        </lane>
    </edge>
    <edge id="410000001" from="4100000001" to="410000001-AddedOffRampNode" name="Nordring" priority="14" type="highway.motorway" spreadType="center" shape="1586.23,325.72 1597.57,339.51 1608.31,353.78 1618.43,368.49 1627.93,383.62 1636.77,399.14 1644.94,415.02 1652.43,431.23 1659.21,447.76 1665.30,464.54 1670.66,481.59 1675.30,498.83 1679.19,516.26 1682.35,533.84 1684.75,551.54 1699.75,683.06 1701.30,700.04 1702.09,717.07 1702.11,734.11 1701.37,751.14 1699.87,768.12 1697.60,785.02 1694.58,801.80 1690.81,818.42 1686.30,834.86 1681.05,851.07 1675.09,867.04 1668.41,882.73 1661.04,898.09 1652.98,913.11 1644.26,927.76 1634.89,942.01 1624.89,955.80 1614.28,969.15 1603.09,982.00 1591.33,994.34 1579.02,1006.14 1566.21,1017.37 1552.89,1028.02 1539.12,1038.06 1524.91,1047.47 1510.29,1056.24 1495.29,1064.33 1479.95,1071.75 1464.29,1078.47 1448.34,1084.48 868.69,1288.33 850.30,1294.39 831.67,1299.70 812.85,1304.26 793.85,1308.04 774.72,1311.06 755.49,1313.31 736.17,1314.77 716.82,1315.46 697.45,1315.36 678.10,1314.48 658.80,1312.82 639.59,1310.39 620.49,1307.18 601.54,1303.19 582.76,1298.46 564.19,1292.97 545.85,1286.72 527.79,1279.74 510.01,1272.05 492.56,1263.63 475.47,1254.53 458.76,1244.74 442.45,1234.28 426.58,1223.18 163.96,1031.36 150.03,1020.70 136.57,1009.45 123.62,997.61 111.20,985.21 99.34,972.28 88.05,958.85 77.37,944.93 67.30,930.57 57.88,915.76 49.11,900.57 41.02,885.00 33.63,869.08 26.93,852.87 20.95,836.36 15.71,819.62 11.20,802.67 7.43,785.52 4.43,768.23 2.19,750.84 0.71,733.34 0.00,715.82 0.06,698.27 0.90,680.74 2.49,663.27 4.86,645.89 7.98,628.61 11.86,611.50 16.48,594.57 46.76,492.64 52.47,474.78 58.93,457.17 66.10,439.85 74.00,422.85 82.60,406.17 91.88,389.88 101.84,373.99 112.46,358.53 123.70,343.53 135.56,329.00 148.02,314.98 161.05,301.49 174.63,288.56 188.75,276.21 203.36,264.45 218.45,253.31 233.98,242.82 249.95,232.98 266.31,223.81 283.04,215.33 300.10,207.56 317.49,200.51 335.14,194.19 353.05,188.60 371.17,183.78 389.47,179.71 407.93,176.40 426.52,173.87 445.18,172.12 463.92,171.14 482.67,170.94 532.61,171.47">
        <lane id="410000001_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="3519.27" shape="1591.19,326.72 1600.09,337.53 1610.91,351.91 1621.10,366.73 1630.68,381.98 1639.58,397.62 1647.82,413.62 1655.36,429.95 1662.20,446.61 1668.33,463.51 1673.73,480.69 1678.41,498.07 1682.33,515.63 1685.51,533.34 1687.93,551.14 1702.93,682.73 1704.49,699.82 1705.29,716.99 1705.31,734.18 1704.56,751.35 1703.05,768.47 1700.76,785.52 1697.72,802.44 1693.91,819.20 1689.37,835.78 1684.07,852.12 1678.06,868.23 1671.33,884.05 1663.89,899.54 1655.77,914.69 1646.97,929.46 1637.52,943.83 1627.44,957.74 1616.74,971.20 1605.46,984.16 1593.60,996.60 1581.18,1008.50 1568.26,1019.82 1554.83,1030.56 1540.95,1040.69 1526.62,1050.18 1511.87,1059.02 1496.75,1067.18 1481.28,1074.66 1465.49,1081.44 1449.44,1087.49 869.72,1291.36 851.24,1297.45 832.49,1302.79 813.54,1307.39 794.41,1311.19 775.16,1314.23 755.80,1316.50 736.35,1317.97 716.87,1318.66 697.37,1318.56 677.89,1317.67 658.46,1316.00 639.12,1313.56 619.89,1310.32 600.82,1306.31 581.92,1301.55 563.22,1296.02 544.76,1289.73 526.58,1282.70 508.68,1274.96 491.11,1266.48 473.91,1257.32 457.09,1247.47 440.67,1236.94 424.72,1225.78 162.04,1033.92 148.03,1023.20 134.46,1011.86 121.41,999.92 108.89,987.42 96.94,974.39 85.55,960.85 74.79,946.82 64.64,932.35 55.14,917.42 46.30,902.11 38.15,886.41 30.70,870.37 23.95,854.03 17.92,837.38 12.64,820.51 8.09,803.43 4.29,786.14 1.27,768.71 -0.99,751.18 -2.48,733.54 -3.20,715.88 -3.14,698.19 -2.29,680.52 -0.69,662.91 1.70,645.39 4.84,627.97 8.75,610.72 13.40,593.69 43.70,491.70 49.44,473.74 55.95,456.01 63.17,438.56 71.13,421.44 79.79,404.64 89.13,388.24 99.16,372.23 109.86,356.66 121.18,341.56 133.12,326.92 145.67,312.80 158.79,299.22 172.47,286.20 186.69,273.76 201.41,261.92 216.60,250.70 232.24,240.13 248.33,230.22 264.80,220.99 281.65,212.45 298.84,204.62 316.35,197.52 334.12,191.16 352.16,185.53 370.41,180.67 388.84,176.57 407.43,173.24 426.15,170.69 444.95,168.93 463.82,167.94 482.67,167.74 528.64,168.23">
            <param key="origId" value="410000001"/>
        </lane>
        <lane id="410000001_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="3519.27" shape="1588.72,328.75 1597.57,339.51 1608.31,353.78 1618.43,368.49 1627.93,383.62 1636.77,399.14 1644.94,415.02 1652.43,431.23 1659.21,447.76 1665.30,464.54 1670.66,481.59 1675.30,498.83 1679.19,516.26 1682.35,533.84 1684.75,551.54 1699.75,683.06 1701.30,700.04 1702.09,717.07 1702.11,734.11 1701.37,751.14 1699.87,768.12 1697.60,785.02 1694.58,801.80 1690.81,818.42 1686.30,834.86 1681.05,851.07 1675.09,867.04 1668.41,882.73 1661.04,898.09 1652.98,913.11 1644.26,927.76 1634.89,942.01 1624.89,955.80 1614.28,969.15 1603.09,982.00 1591.33,994.34 1579.02,1006.14 1566.21,1017.37 1552.89,1028.02 1539.12,1038.06 1524.91,1047.47 1510.29,1056.24 1495.29,1064.33 1479.95,1071.75 1464.29,1078.47 1448.34,1084.48 868.69,1288.33 850.30,1294.39 831.67,1299.70 812.85,1304.26 793.85,1308.04 774.72,1311.06 755.49,1313.31 736.17,1314.77 716.82,1315.46 697.45,1315.36 678.10,1314.48 658.80,1312.82 639.59,1310.39 620.49,1307.18 601.54,1303.19 582.76,1298.46 564.19,1292.97 545.85,1286.72 527.79,1279.74 510.01,1272.05 492.56,1263.63 475.47,1254.53 458.76,1244.74 442.45,1234.28 426.58,1223.18 163.96,1031.36 150.03,1020.70 136.57,1009.45 123.62,997.61 111.20,985.21 99.34,972.28 88.05,958.85 77.37,944.93 67.30,930.57 57.88,915.76 49.11,900.57 41.02,885.00 33.63,869.08 26.93,852.87 20.95,836.36 15.71,819.62 11.20,802.67 7.43,785.52 4.43,768.23 2.19,750.84 0.71,733.34 0.00,715.82 0.06,698.27 0.90,680.74 2.49,663.27 4.86,645.89 7.98,628.61 11.86,611.50 16.48,594.57 46.76,492.64 52.47,474.78 58.93,457.17 66.10,439.85 74.00,422.85 82.60,406.17 91.88,389.88 101.84,373.99 112.46,358.53 123.70,343.53 135.56,329.00 148.02,314.98 161.05,301.49 174.63,288.56 188.75,276.21 203.36,264.45 218.45,253.31 233.98,242.82 249.95,232.98 266.31,223.81 283.04,215.33 300.10,207.56 317.49,200.51 335.14,194.19 353.05,188.60 371.17,183.78 389.47,179.71 407.93,176.40 426.52,173.87 445.18,172.12 463.92,171.14 482.67,170.94 528.61,171.43">
            <param key="origId" value="410000001"/>
        </lane>
        <lane id="410000001_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="3519.27" shape="1586.25,330.78 1595.05,341.49 1605.71,355.65 1615.76,370.25 1625.18,385.26 1633.96,400.66 1642.06,416.42 1649.50,432.51 1656.22,448.91 1662.27,465.57 1667.59,482.49 1672.19,499.59 1676.05,516.89 1679.19,534.34 1681.57,551.94 1696.57,683.39 1698.11,700.26 1698.89,717.15 1698.91,734.04 1698.18,750.93 1696.69,767.77 1694.44,784.52 1691.44,801.16 1687.71,817.64 1683.23,833.94 1678.03,850.02 1672.12,865.85 1665.49,881.41 1658.19,896.64 1650.19,911.53 1641.55,926.06 1632.26,940.19 1622.34,953.86 1611.82,967.10 1600.72,979.84 1589.06,992.08 1576.86,1003.78 1564.16,1014.92 1550.95,1025.48 1537.29,1035.43 1523.20,1044.76 1508.71,1053.46 1493.83,1061.48 1478.62,1068.84 1463.09,1075.50 1447.24,1081.47 867.66,1285.30 849.36,1291.33 830.85,1296.61 812.16,1301.13 793.29,1304.89 774.28,1307.89 755.18,1310.12 735.99,1311.57 716.77,1312.26 697.53,1312.16 678.31,1311.29 659.14,1309.64 640.06,1307.22 621.09,1304.04 602.26,1300.07 583.60,1295.37 565.16,1289.92 546.94,1283.71 529.00,1276.78 511.34,1269.14 494.01,1260.78 477.03,1251.74 460.43,1242.01 444.23,1231.62 428.44,1220.58 165.88,1028.80 152.03,1018.20 138.68,1007.04 125.83,995.30 113.51,983.00 101.74,970.17 90.55,956.85 79.95,943.04 69.96,928.79 60.62,914.10 51.92,899.03 43.89,883.59 36.56,867.79 29.91,851.71 23.98,835.34 18.78,818.73 14.31,801.91 10.57,784.90 7.59,767.75 5.37,750.50 3.90,733.14 3.20,715.76 3.26,698.35 4.09,680.96 5.67,663.63 8.02,646.39 11.12,629.25 14.97,612.28 19.56,595.45 49.82,493.58 55.50,475.82 61.91,458.33 69.03,441.14 76.87,424.26 85.41,407.70 94.63,391.52 104.52,375.75 115.06,360.40 126.22,345.50 138.00,331.08 150.37,317.16 163.31,303.76 176.79,290.92 190.81,278.66 205.31,266.98 220.30,255.92 235.72,245.51 251.57,235.74 267.82,226.63 284.43,218.21 301.36,210.50 318.63,203.50 336.16,197.22 353.94,191.67 371.93,186.89 390.10,182.85 408.43,179.56 426.89,177.05 445.41,175.31 464.02,174.34 482.67,174.14 528.57,174.63">
            <param key="origId" value="410000001"/>
        </lane>
        <param key="ref" value="A 399"/>
    </edge>
    <edge id="410000001-AddedOffRampEdge" from="410000001-AddedOffRampNode" to="4100000133" name="Nordring" priority="14" type="highway.motorway" spreadType="center" shape="532.62,169.87 632.62,170.93">
        <lane id="410000001-AddedOffRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="94.46" shape="536.67,165.11 631.12,166.11">
            <param key="origId" value="410000001"/>
        </lane>
        <lane id="410000001-AddedOffRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="94.46" shape="536.64,168.31 631.09,169.31">
            <param key="origId" value="410000001"/>
        </lane>
        <lane id="410000001-AddedOffRampEdge_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="94.46" shape="536.61,171.51 631.06,172.51">
            <param key="origId" value="410000001"/>
        </lane>
        <lane id="410000001-AddedOffRampEdge_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="94.46" shape="536.57,174.71 631.02,175.71">
            <param key="origId" value="410000001"/>
        </lane>
        <param key="ref" value="A 399"/>
    </edge>
    <edge id="410000002" from="4100000133" to="4100000134" name="Nordring" priority="14" type="highway.motorway" spreadType="center">
        <lane id="410000002_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="496.63" shape="634.26,169.35 1130.80,174.61">
            <param key="origId" value="410000002"/>
        </lane>
        <lane id="410000002_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="496.63" shape="634.16,172.55 1130.76,177.81">
            <param key="origId" value="410000002"/>
        </lane>
        <lane id="410000002_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="496.63" shape="634.05,175.75 1130.73,181.01">
            <param key="origId" value="410000002"/>
        </lane>
        <param key="ref" value="A 399"/>
    </edge>
    <edge id="410000003" from="4100000134" to="4100000001" name="Nordring" priority="14" type="highway.motorway" spreadType="center" shape="1132.41,176.23 1272.16,177.72 1290.07,178.29 1307.94,179.63 1325.74,181.71 1343.45,184.57 1361.01,188.17 1378.40,192.52 1395.60,197.59 1412.56,203.40 1429.26,209.92 1445.67,217.14 1461.75,225.06 1477.49,233.66 1492.85,242.92 1507.78,252.81 1522.30,263.34 1536.34,274.47 1549.90,286.19 1562.96,298.49 1575.48,311.32 1587.42,324.65">
        <lane id="410000003_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="492.82" acceleration="1" shape="1133.95,171.45 1272.27,172.92 1290.32,173.50 1308.40,174.85 1326.40,176.96 1344.31,179.84 1362.08,183.49 1379.66,187.88 1397.05,193.01 1414.21,198.89 1431.10,205.49 1447.69,212.79 1463.96,220.80 1479.88,229.50 1495.41,238.86 1510.52,248.87 1525.20,259.52 1539.40,270.77 1553.12,282.63 1566.33,295.06 1578.99,308.04 1588.36,318.50">
            <param key="origId" value="410000003"/>
        </lane>
        <lane id="410000003_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="492.82" shape="1133.92,174.65 1272.20,176.12 1290.15,176.69 1308.10,178.03 1325.96,180.13 1343.74,182.99 1361.37,186.61 1378.82,190.97 1396.08,196.06 1413.11,201.89 1429.88,208.44 1446.34,215.69 1462.48,223.64 1478.28,232.27 1493.70,241.56 1508.69,251.50 1523.26,262.07 1537.36,273.23 1550.97,285.00 1564.08,297.35 1576.65,310.22 1585.97,320.64">
            <param key="origId" value="410000003"/>
        </lane>
        <lane id="410000003_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="492.82" shape="1133.88,177.85 1272.13,179.32 1289.98,179.89 1307.79,181.22 1325.52,183.30 1343.16,186.14 1360.66,189.73 1377.98,194.06 1395.11,199.11 1412.01,204.90 1428.65,211.40 1444.99,218.59 1461.01,226.48 1476.69,235.05 1491.99,244.27 1506.87,254.13 1521.33,264.62 1535.32,275.70 1548.83,287.38 1561.84,299.63 1574.31,312.41 1583.59,322.77">
            <param key="origId" value="410000003"/>
        </lane>
        <lane id="410000003_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="492.82" shape="1133.85,181.05 1272.06,182.52 1289.81,183.09 1307.48,184.41 1325.08,186.47 1342.58,189.29 1359.95,192.85 1377.14,197.15 1394.14,202.16 1410.91,207.91 1427.42,214.36 1443.64,221.49 1459.54,229.32 1475.10,237.83 1490.28,246.98 1505.05,256.76 1519.40,267.17 1533.28,278.17 1546.69,289.76 1559.60,301.91 1571.97,314.60 1581.21,324.91">
            <param key="origId" value="410000003"/>
        </lane>
        <param key="ref" value="A 399"/>
    </edge>
    <edge id="410000004" from="4100000133" to="4100000177" priority="9" type="highway.motorway_link" spreadType="center" shape="632.67,166.13 672.25,167.38 686.48,165.19 700.58,162.31 714.53,158.76 728.29,154.55 741.84,149.69 755.13,144.17 768.15,138.03 780.85,131.26 788.38,126.62 795.52,121.36 802.21,115.56 808.41,109.24 814.08,102.45 819.19,95.22 823.70,87.59 827.58,79.63 830.81,71.39 833.36,62.91 835.23,54.25 836.39,45.47 836.84,36.62 837.17,4.75">
        <lane id="410000004_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="16.67" length="292.85" shape="634.36,166.18 672.25,167.38 686.48,165.19 700.58,162.31 714.53,158.76 728.29,154.55 741.84,149.69 755.13,144.17 768.15,138.03 780.85,131.26 788.38,126.62 795.52,121.36 802.21,115.56 808.41,109.24 814.08,102.45 819.19,95.22 823.70,87.59 827.58,79.63 830.81,71.39 833.36,62.91 835.23,54.25 836.39,45.47 836.84,36.62 837.10,11.95">
            <param key="origId" value="410000004"/>
        </lane>
    </edge>
    <edge id="410000005" from="4100000178" to="4100000134" priority="9" type="highway.motorway_link" spreadType="center" shape="931.42,5.75 931.08,37.62 931.34,46.48 932.32,55.28 934.00,63.98 936.37,72.51 939.43,80.82 943.14,88.86 947.48,96.58 952.44,103.92 957.96,110.83 964.03,117.28 970.60,123.22 977.62,128.62 985.05,133.43 997.61,140.46 1010.49,146.88 1023.66,152.67 1037.10,157.82 1050.77,162.33 1064.65,166.17 1078.68,169.35 1092.86,171.84 1132.46,171.43">
        <lane id="410000005_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="292.91" shape="931.34,12.95 931.08,37.62 931.34,46.48 932.32,55.28 934.00,63.98 936.37,72.51 939.43,80.82 943.14,88.86 947.48,96.58 952.44,103.92 957.96,110.83 964.03,117.28 970.60,123.22 977.62,128.62 985.05,133.43 997.61,140.46 1010.49,146.88 1023.66,152.67 1037.10,157.82 1050.77,162.33 1064.65,166.17 1078.68,169.35 1092.86,171.84 1130.83,171.45">
            <param key="origId" value="410000005"/>
        </lane>
    </edge>
    <edge id="410000006#0" from="4100000201" to="4100000177" name="Walsroder Straße" priority="12" type="highway.primary">
        <lane id="410000006#0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="444.25" shape="387.37,-1.60 831.59,3.09">
            <param key="origId" value="410000006"/>
        </lane>
    </edge>
    <edge id="410000006#1" from="4100000177" to="4100000178" name="Walsroder Straße" priority="12" type="highway.primary">
        <lane id="410000006#1_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="83.06" shape="842.79,3.21 925.84,4.09">
            <param key="origId" value="410000006"/>
        </lane>
    </edge>
    <edge id="410000006#2" from="4100000178" to="4100000202" name="Walsroder Straße" priority="12" type="highway.primary">
        <lane id="410000006#2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="444.26" shape="937.04,4.21 1381.27,8.94">
            <param key="origId" value="410000006"/>
        </lane>
    </edge>

    <junction id="4100000001" type="priority" x="1586.23" y="325.72" incLanes="410000003_0 410000003_1 410000003_2 410000003_3" intLanes=":4100000001_0_0 :4100000001_0_1 :4100000001_0_2" shape="1585.01,331.80 1592.43,325.70 1591.10,322.78 1591.04,321.52 1590.98,320.28 1590.58,318.95 1589.55,317.44 1580.02,325.98">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="410000001-AddedOffRampNode" type="priority" x="532.61" y="171.47" incLanes="410000001_0 410000001_1 410000001_2" intLanes=":410000001-AddedOffRampNode_0_0 :410000001-AddedOffRampNode_0_1 :410000001-AddedOffRampNode_0_2 :410000001-AddedOffRampNode_0_3" shape="536.55,176.31 536.69,163.51 533.65,164.31 531.70,165.83 530.45,166.41 528.66,166.63 528.55,176.23">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="4100000133" type="priority" x="632.60" y="172.53" incLanes="410000001-AddedOffRampEdge_0 410000001-AddedOffRampEdge_1 410000001-AddedOffRampEdge_2 410000001-AddedOffRampEdge_3" intLanes=":4100000133_0_0 :4100000133_1_0 :4100000133_1_1 :4100000133_1_2" shape="634.00,177.35 634.41,164.58 631.14,164.51 631.00,177.31">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="4100000134" type="priority" x="1132.39" y="177.83" incLanes="410000002_0 410000002_1 410000002_2 410000005_0" intLanes=":4100000134_0_0 :4100000134_0_1 :4100000134_0_2 :4100000134_3_0" shape="1133.83,182.65 1133.97,169.85 1130.85,169.85 1130.71,182.61">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="4100000177" type="priority" x="837.17" y="4.75" incLanes="-410000006#1_0 410000006#0_0 410000004_0" intLanes=":4100000177_0_0 :4100000177_6_0 :4100000177_2_0 :4100000177_7_0 :4100000177_4_0 :4100000177_5_0" shape="842.74,8.01 842.80,1.61 831.61,1.49 831.54,7.89 833.76,8.36 834.53,8.92 835.07,9.71 835.40,10.71 835.50,11.93 838.70,11.97 839.16,9.75 839.73,8.98 840.51,8.43 841.51,8.11">
        <request index="0" response="000000" foes="111000" cont="0"/>
        <request index="1" response="100100" foes="100100" cont="1"/>
        <request index="2" response="000000" foes="100010" cont="0"/>
        <request index="3" response="010001" foes="010001" cont="1"/>
        <request index="4" response="000001" foes="001001" cont="0"/>
        <request index="5" response="000101" foes="000111" cont="0"/>
    </junction>
    <junction id="4100000178" type="priority" x="931.42" y="5.75" incLanes="-410000006#2_0 410000006#1_0" intLanes=":4100000178_0_0 :4100000178_1_0 :4100000178_6_0 :4100000178_3_0 :4100000178_7_0 :4100000178_8_0" shape="936.99,9.01 937.05,2.61 925.85,2.49 925.79,8.89 928.00,9.36 928.78,9.92 929.32,10.71 929.65,11.71 929.74,12.93 932.94,12.97 933.41,10.75 933.98,9.98 934.76,9.43 935.76,9.11">
        <request index="0" response="000000" foes="010000" cont="0"/>
        <request index="1" response="000000" foes="110000" cont="0"/>
        <request index="2" response="001000" foes="001000" cont="1"/>
        <request index="3" response="000000" foes="000100" cont="0"/>
        <request index="4" response="000011" foes="000011" cont="1"/>
        <request index="5" response="000010" foes="000010" cont="1"/>
    </junction>
    <junction id="4100000201" type="priority" x="387.35" y="0.00" incLanes="-410000006#0_0" intLanes=":4100000201_0_0" shape="387.35,0.00 387.32,3.20 387.35,0.00">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="4100000202" type="priority" x="1381.25" y="10.54" incLanes="410000006#2_0" intLanes=":4100000202_0_0" shape="1381.25,10.54 1381.28,7.34 1381.25,10.54">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>

    <junction id=":4100000177_6_0" type="internal" x="841.56" y="5.60" incLanes=":4100000177_1_0 410000004_0 410000006#0_0" intLanes=":4100000177_2_0 :4100000177_5_0"/>
    <junction id=":4100000177_7_0" type="internal" x="832.78" y="3.90" incLanes=":4100000177_3_0 -410000006#1_0 410000004_0" intLanes=":4100000177_0_0 :4100000177_4_0"/>
    <junction id=":4100000178_6_0" type="internal" x="935.81" y="6.60" incLanes=":4100000178_2_0 410000006#1_0" intLanes=":4100000178_3_0"/>
    <junction id=":4100000178_7_0" type="internal" x="928.28" y="4.67" incLanes=":4100000178_4_0 -410000006#2_0" intLanes=":4100000178_0_0 :4100000178_1_0"/>
    <junction id=":4100000178_8_0" type="internal" x="927.03" y="4.90" incLanes=":4100000178_5_0 -410000006#2_0" intLanes=":4100000178_1_0"/>

    <connection from="-410000006#0" to="410000006#0" fromLane="0" toLane="0" via=":4100000201_0_0" dir="t" state="M"/>
    <connection from="-410000006#1" to="-410000006#0" fromLane="0" toLane="0" via=":4100000177_0_0" dir="s" state="M"/>
    <connection from="-410000006#1" to="410000006#1" fromLane="0" toLane="0" via=":4100000177_1_0" dir="t" state="m"/>
    <connection from="-410000006#2" to="410000005" fromLane="0" toLane="0" via=":4100000178_0_0" dir="r" state="M"/>
    <connection from="-410000006#2" to="-410000006#1" fromLane="0" toLane="0" via=":4100000178_1_0" dir="s" state="M"/>
    <connection from="-410000006#2" to="410000006#2" fromLane="0" toLane="0" via=":4100000178_2_0" dir="t" state="m"/>
    <connection from="410000001" to="410000001-AddedOffRampEdge" fromLane="0" toLane="0" via=":410000001-AddedOffRampNode_0_0" dir="s" state="M"/>
    <connection from="410000001" to="410000001-AddedOffRampEdge" fromLane="0" toLane="1" via=":410000001-AddedOffRampNode_0_1" dir="s" state="M"/>
    <connection from="410000001" to="410000001-AddedOffRampEdge" fromLane="1" toLane="2" via=":410000001-AddedOffRampNode_0_2" dir="s" state="M"/>
    <connection from="410000001" to="410000001-AddedOffRampEdge" fromLane="2" toLane="3" via=":410000001-AddedOffRampNode_0_3" dir="s" state="M"/>
    <connection from="410000001-AddedOffRampEdge" to="410000004" fromLane="0" toLane="0" via=":4100000133_0_0" dir="s" state="M"/>
    <connection from="410000001-AddedOffRampEdge" to="410000002" fromLane="1" toLane="0" via=":4100000133_1_0" dir="s" state="M"/>
    <connection from="410000001-AddedOffRampEdge" to="410000002" fromLane="2" toLane="1" via=":4100000133_1_1" dir="s" state="M"/>
    <connection from="410000001-AddedOffRampEdge" to="410000002" fromLane="3" toLane="2" via=":4100000133_1_2" dir="s" state="M"/>
    <connection from="410000002" to="410000003" fromLane="0" toLane="1" via=":4100000134_0_0" dir="s" state="M"/>
    <connection from="410000002" to="410000003" fromLane="1" toLane="2" via=":4100000134_0_1" dir="s" state="M"/>
    <connection from="410000002" to="410000003" fromLane="2" toLane="3" via=":4100000134_0_2" dir="s" state="M"/>
    <connection from="410000003" to="410000001" fromLane="1" toLane="0" via=":4100000001_0_0" dir="s" state="M"/>
    <connection from="410000003" to="410000001" fromLane="2" toLane="1" via=":4100000001_0_1" dir="s" state="M"/>
    <connection from="410000003" to="410000001" fromLane="3" toLane="2" via=":4100000001_0_2" dir="s" state="M"/>
    <connection from="410000004" to="-410000006#0" fromLane="0" toLane="0" via=":4100000177_4_0" dir="r" state="m"/>
    <connection from="410000004" to="410000006#1" fromLane="0" toLane="0" via=":4100000177_5_0" dir="l" state="m"/>
    <connection from="410000005" to="410000003" fromLane="0" toLane="0" via=":4100000134_3_0" dir="s" state="M"/>
    <connection from="410000006#0" to="410000006#1" fromLane="0" toLane="0" via=":4100000177_2_0" dir="s" state="M"/>
    <connection from="410000006#0" to="-410000006#0" fromLane="0" toLane="0" via=":4100000177_3_0" dir="t" state="m"/>
    <connection from="410000006#1" to="410000006#2" fromLane="0" toLane="0" via=":4100000178_3_0" dir="s" state="M"/>
    <connection from="410000006#1" to="410000005" fromLane="0" toLane="0" via=":4100000178_4_0" dir="l" state="m"/>
    <connection from="410000006#1" to="-410000006#1" fromLane="0" toLane="0" via=":4100000178_5_0" dir="t" state="m"/>
    <connection from="410000006#2" to="-410000006#2" fromLane="0" toLane="0" via=":4100000202_0_0" dir="t" state="M"/>

    <connection from=":4100000001_0" to="410000001" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000001_0" to="410000001" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4100000001_0" to="410000001" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":410000001-AddedOffRampNode_0" to="410000001-AddedOffRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":410000001-AddedOffRampNode_0" to="410000001-AddedOffRampEdge" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":410000001-AddedOffRampNode_0" to="410000001-AddedOffRampEdge" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":410000001-AddedOffRampNode_0" to="410000001-AddedOffRampEdge" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":4100000133_0" to="410000004" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000133_1" to="410000002" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000133_1" to="410000002" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4100000133_1" to="410000002" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":4100000134_0" to="410000003" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":4100000134_0" to="410000003" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":4100000134_0" to="410000003" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":4100000134_3" to="410000003" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000177_0" to="-410000006#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000177_1" to="410000006#1" fromLane="0" toLane="0" via=":4100000177_6_0" dir="t" state="m"/>
    <connection from=":4100000177_6" to="410000006#1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":4100000177_2" to="410000006#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000177_3" to="-410000006#0" fromLane="0" toLane="0" via=":4100000177_7_0" dir="t" state="m"/>
    <connection from=":4100000177_7" to="-410000006#0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":4100000177_4" to="-410000006#0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":4100000177_5" to="410000006#1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":4100000178_0" to="410000005" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":4100000178_1" to="-410000006#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000178_2" to="410000006#2" fromLane="0" toLane="0" via=":4100000178_6_0" dir="t" state="m"/>
    <connection from=":4100000178_6" to="410000006#2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":4100000178_3" to="410000006#2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4100000178_4" to="410000005" fromLane="0" toLane="0" via=":4100000178_7_0" dir="l" state="m"/>
    <connection from=":4100000178_7" to="410000005" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":4100000178_5" to="-410000006#1" fromLane="0" toLane="0" via=":4100000178_8_0" dir="t" state="m"/>
    <connection from=":4100000178_8" to="-410000006#1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":4100000201_0" to="410000006#0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":4100000202_0" to="-410000006#2" fromLane="0" toLane="0" dir="t" state="M"/>

</net>
